"""Names and results: errors that name the argument as written, unknown
keywords listed against the signature, keyword-only Plant and step_counts,
NaN for estimates a scheme does not have, the stable flag, short reprs,
plot titles from the data, and a clean ``sph`` namespace."""

from __future__ import annotations

import inspect
import math
import pickle
import re
import types

import numpy as np
import pytest

import sph

P = sph.Plant.paper()


@pytest.mark.parametrize(
    "call, param",
    [
        (lambda: sph.SPH(P, ts="0.025"), "ts"),
        (lambda: sph.SPH(P, kp="1"), "kp"),
        (lambda: sph.SPH(P, h_method=3), "h_method"),
        (lambda: sph.SPH(P, friction=3), "friction"),
        (lambda: sph.SPH("plant"), "plant"),
        (lambda: sph.SPPID(P, saturation_v=[1.0]), "saturation_v"),
        (lambda: sph.Plant("500", b=8.0, delay_s=0.12), "a"),
        (lambda: sph.Plant(500.0, b=8.0, delay_s=0.12, counts_per_turn=1024.5), "counts_per_turn"),
        (lambda: sph.FrictionCompensator(in_band=1), "in_band"),
        (lambda: sph.simulate_linear(sph.SPH(P), disturbance=None), "disturbance"),
        (lambda: sph.simulate_linear("ctl"), "controller"),
        (lambda: sph.phi(sph.SPH(P), "w"), "omega"),
        (lambda: sph.margin(sph.SPH(P), 3.0), "true_plant"),
        (lambda: sph.SPH(P).step("1", 0.0), "reference_rad"),
        (lambda: sph.SPH(P).step_counts(1, 0.0, "2"), "measured_counts"),
        (lambda: sph.tuned_designs(schemes=3), "schemes"),
        (lambda: sph.Plant.for_mass(7.0, physics=3), "physics"),
        (lambda: sph.sweep("paper", "x"), "n"),
        (lambda: sph.sweep("paper", 2, slope_deg="x"), "slope_deg"),
        (lambda: sph.delta(P, "m", 1.0), "model"),
        (lambda: sph.identify("a", [1.0], [2.0]), "time_s"),
    ],
)
def test_type_errors_name_the_argument(call, param) -> None:
    with pytest.raises(TypeError) as ei:
        call()
    msg = str(ei.value)
    assert msg.startswith(param + " must be"), msg
    assert ei.value.param == param


def test_unknown_keywords_list_the_accepted_ones() -> None:
    for f, bad in (
        (sph.SPH, "Ts"),
        (sph.SP, "lam"),
        (sph.SPPID, "poles"),
        (sph.SPF, "t0_s"),
        (sph.SPIMPACT, "filter_s"),
        (sph.DSMCIS, "lam"),
        (sph.FrictionCompensator, "band"),
    ):
        args = () if f is sph.FrictionCompensator else (P,)
        with pytest.raises(TypeError) as ei:
            f(*args, **{bad: 0.025})
        msg = str(ei.value)
        accepted = re.findall(r"'([^']+)'", msg.split("accepts", 1)[1])
        # The list is the signature's (help() and the stubs show the same).
        assert accepted == list(inspect.signature(f).parameters), msg
        assert f"unexpected keyword argument '{bad}'" in msg
    with pytest.raises(TypeError, match="'delay_s'") as ei:
        sph.Plant(500.0, b=8.0, delay=0.12)
    with pytest.raises(TypeError) as ei:
        sph.simulate_linear(sph.SPH(P), t_end=5.0)
    assert "'t_end_s'" in str(ei.value) and "'t_end'" in str(ei.value)
    with pytest.raises(TypeError, match="'omega_max_rad_s'"):
        sph.margin(sph.SPH(P), P, omega_max=10.0)


def test_parameter_error_param_matches_the_message_and_value_is_given() -> None:
    cases = [
        (lambda: sph.SPH(P, h_method="zoh"), "h_method", "zoh"),
        (lambda: sph.FrictionCompensator(in_band="hold"), "in_band", "hold"),
        (lambda: sph.simulate_linear(sph.SPH(P), disturbance="sine"), "disturbance", "sine"),
        (lambda: sph.tuned_designs("best"), "tuning", "best"),
        (lambda: sph.Plant(10**400, b=1.0, delay_s=0.0), "a", math.inf),
        (lambda: sph.SPH(P, ts=-1.0), "ts", -1.0),
        (lambda: sph.Plant(1.0, b=1.0, delay_s=0.0, counts_per_turn=0), "counts_per_turn", 0.0),
    ]
    for f, param, value in cases:
        with pytest.raises(sph.ParameterError) as ei:
            f()
        assert ei.value.param == param
        assert str(ei.value).startswith(param), str(ei.value)
        assert ei.value.value == value
    # A scenario's unknown scheme: the key the message names, the name given.
    with pytest.raises(sph.ParameterError) as ei:
        sph.simulate({"controller": {"scheme": "nope"}})
    assert ei.value.param == "controller.scheme"
    assert str(ei.value).startswith("controller.scheme")
    assert ei.value.value == "nope"
    # The scheme argument: named as the user wrote it.
    with pytest.raises(sph.ParameterError) as ei:
        sph.simulate("paper", scheme="nope")
    assert ei.value.param == "scheme" and str(ei.value).startswith("scheme")
    assert ei.value.value == "nope" and "sp-h" in str(ei.value)


def test_plant_is_keyword_only_after_a_and_carries_the_encoder() -> None:
    with pytest.raises(TypeError):
        sph.Plant(500.0, 0.12, 8.0)  # type: ignore[misc]
    p = sph.Plant(500.0, b=8.0, delay_s=0.12, counts_per_turn=1024)
    assert (p.a, p.b, p.delay_s, p.counts_per_turn) == (500.0, 8.0, 0.12, 1024)
    assert p.rad_per_count == pytest.approx(2 * math.pi / 1024, rel=1e-15)
    assert sph.Plant(500.0, b=8.0, delay_s=0.12).rad_per_count is None
    assert P.counts_per_turn == 4 and P.rad_per_count == math.pi / 2
    assert eval(repr(p), {"Plant": sph.Plant}) == p
    assert pickle.loads(pickle.dumps(p)) == p and hash(pickle.loads(pickle.dumps(p))) == hash(p)
    assert p != p.with_counts_per_turn(None) and p.with_delay(0.1).counts_per_turn == 1024
    ctl = sph.SPH(p)
    assert eval(repr(ctl), vars(sph)).model == p
    assert pickle.loads(pickle.dumps(ctl)).model == p


def test_settling_band_is_one_count_of_the_encoder() -> None:
    # The same run with a 4-count and a 1,024-count encoder: only the band
    # (one count) differs; without an encoder there is no band at all.
    base = sph.Plant(P.a, b=P.b, delay_s=P.delay_s)
    runs = {}
    for cpt in (4, 1024, None):
        plant = base.with_counts_per_turn(cpt)
        runs[cpt] = sph.simulate_linear(sph.SPH(plant, output_limit_v=1e9), t_end_s=10.0)
    np.testing.assert_array_equal(runs[4].output_rad, runs[1024].output_rad)
    assert runs[4].settling_band_rad == math.pi / 2
    assert runs[1024].settling_band_rad == pytest.approx(2 * math.pi / 1024)
    assert runs[None].settling_band_rad is None and runs[None].settling_s is None
    # Independent truth: the last time |e| leaves the band, from the
    # samples themselves (the fine grid can only settle later).
    for cpt in (4, 1024):
        r = runs[cpt]
        e = np.abs(r.error_rad)
        after = r.t_s >= 2.0
        out = r.t_s[after & (e > r.settling_band_rad)]
        assert r.settling_s is not None and r.settling_s >= (out[-1] - 2.0 if out.size else 0.0)
    assert runs[1024].settling_s > runs[4].settling_s
    # The true plant's encoder wins over the model's.
    r = sph.simulate_linear(sph.SPH(P, output_limit_v=1e9), plant=base.with_counts_per_turn(1024), t_end_s=10.0)
    assert r.settling_band_rad == pytest.approx(2 * math.pi / 1024)


def test_estimates_a_scheme_does_not_have_are_nan() -> None:
    sp, sph_ = sph.SP(P), sph.SPH(P)
    for c in (sp, sph_):
        c.step(1.0, 0.0)
    assert math.isnan(sp.disturbance_estimate_v) and math.isnan(sp.signals["disturbance_estimate_v"])
    assert np.isnan(sp.run([1.0, 1.0], [0.0, 0.1])["disturbance_estimate_v"]).all()
    assert math.isfinite(sph_.disturbance_estimate_v)
    r = sph.simulate_linear(sph.SP(P, output_limit_v=1e9), t_end_s=4.0)
    assert np.isnan(r.disturbance_estimate_v).all() and np.isfinite(r.output_rad).all()
    # The robot's slope estimate of SP: null, not a flat 0°.
    m = sph.simulate("paper", scheme="sp").metrics
    assert m["slope_estimate_deg"] is None
    assert sph.simulate("paper", scheme="sp-h").metrics["slope_estimate_deg"] is not None


def test_linear_results_flag_an_unstable_loop() -> None:
    # Independent truth: the loop diverges (|e| grows by orders of
    # magnitude) exactly when the flag says unstable.
    # Half as much delay again as the model: kp = 0.2 V/rad stays stable,
    # 0.3 V/rad does not.
    late = P.with_delay(1.5 * P.delay_s)
    for kp, stable in ((0.2, True), (0.3, False)):
        r = sph.simulate_linear(sph.SPH(P, kp=kp, output_limit_v=1e9), plant=late, t_end_s=10.0, disturbance="none")
        assert r.stable is stable and (r.spectral_radius < 1) is stable
        assert r.metrics["stable"] is stable
        e = np.abs(r.error_rad)
        grows = e[-40:].max() > 100 * e[40:80].max()
        assert grows is not stable, (kp, e[40:80].max(), e[-40:].max())


def test_result_reprs_are_short() -> None:
    r = sph.simulate_linear(sph.SPH(P), t_end_s=20.0)
    text = repr(r)
    assert len(text) < 700 and "<array (800,) float64>" in text and "settling_band_rad=" in text
    m = sph.margin(sph.SPH(P), sph.inertia_mismatch(P, 4.0))
    assert len(repr(m)) < 500 and "min_margin=" in repr(m)
    s = sph.simulate("paper", scheme="sp-h")
    assert len(repr(s)) < 600


def test_free_parameter_is_the_keyword() -> None:
    designs = {d["scheme"]: d for d in sph.tuned_designs("lambda")}
    for name, cls in (("sp-h", sph.SPH), ("sp-f", sph.SPF), ("sp-impact", sph.SPIMPACT), ("dsmc-is", sph.DSMCIS)):
        key = designs[name]["free_parameter"]
        assert key in inspect.signature(cls).parameters, (name, key)
        assert getattr(cls(P, **{key: designs[name]["free_value"]}), key) == pytest.approx(designs[name]["free_value"]) or key == "lam"
    assert designs["sp-h"]["free_parameter"] == "lam"


def test_margin_against_a_mismatch() -> None:
    # Against our own grid of phi/|delta|, and the sampled radius beside it.
    ctl = sph.SPH(P)
    true = sph.inertia_mismatch(P, 4.0)
    m = sph.margin(ctl, true, omega_min_rad_s=0.01, omega_max_rad_s=1000.0, points=2001)
    w = np.logspace(-2, 3, 2001)
    ratio = sph.phi(ctl, w) / np.abs(sph.delta(true, P, w))
    assert m.min_margin == pytest.approx(ratio.min(), rel=1e-9)
    assert m.omega_at_min_rad_s == pytest.approx(w[np.argmin(ratio)], rel=1e-9)
    assert m.nyquist_rad_s == pytest.approx(math.pi / 0.025)
    assert m.stable and 0 < m.spectral_radius < 1
    assert m.spectral_radius == pytest.approx(sph.simulate_linear(ctl, plant=true).spectral_radius, rel=1e-12)
    with pytest.raises(sph.ParameterError, match="omega") as ei:
        sph.phi(ctl, [-1.0, 1.0])
    assert ei.value.param == "omega"
    with pytest.raises(sph.ParameterError, match="omega"):
        sph.delta(P, P, -2.0)
    with pytest.raises(sph.ParameterError) as ei:
        sph.margin(ctl, true, omega_min_rad_s=-1.0)
    assert ei.value.param == "omega_min_rad_s"


def test_plot_titles_come_from_the_data() -> None:
    plot = pytest.importorskip("sph.plot")
    r = sph.simulate_linear(sph.SPH(P), t_end_s=4.0, reference_rad=2.0, amplitude=0.5, t_disturbance_s=1.0)
    assert plot.describe_linear(r) == "2 rad reference, 0.5 V step input disturbance at t = 1 s"
    title = plot.fig5(results=[r])._suptitle.get_text()
    assert "Fig. 5" not in title and "0.5 V step" in title
    ramp = sph.simulate_linear(sph.SPH(P), t_end_s=4.0, disturbance="ramp", amplitude=1.0)
    assert plot.describe_linear(ramp) == "π rad reference, 1 V/s ramp input disturbance from t = 2 s"
    none = sph.simulate_linear(sph.SPH(P), t_end_s=2.0, disturbance="none")
    assert plot.describe_linear(none) == "π rad reference, no disturbance"


def test_the_namespace_is_clean() -> None:
    public = {n for n in dir(sph) if not n.startswith("_")}
    modules = {n for n in public if isinstance(getattr(sph, n), types.ModuleType)}
    assert public - modules == set(sph.__all__) - {"__version__"}
    for leaked in ("np", "os", "Dict", "Any", "Optional", "Union", "ScenarioLike"):
        assert not hasattr(sph, leaked), leaked
