//! What a Monte Carlo sweep draws, and how: [`SweepSpec`]. Every drawn
//! number is a function of (seed, run index, dimension) alone (see
//! [`stream`](super::stream)), so run `i` is the same scenario whoever runs
//! it, in whatever chunk.
//!
//! **Dimensions.** A fixed number per quantity, whether drawn or not, so
//! that drawing one more quantity never changes the others: 0 slope, 1
//! payload, 2–21 the five per-motor scales (`K_m`, `J_m`, `ν`, stiction,
//! Coulomb; four motors each), 22–25 the four delay offsets; a `vary` key
//! takes a dimension from its own name (FNV-1a), so neither the order of
//! the keys nor adding one changes the others' draws.

use serde::{Deserialize, Serialize};
use sph_core::SchemeName;

use crate::error::{Error, Result};
use crate::random::{unit, Permutation};
use crate::scenario::{NumberKey, Scenario};

/// A closed range `[lo, hi]` (`lo <= hi`, both finite).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Range {
    /// `[lo, hi]`.
    pub fn new(lo: f64, hi: f64) -> Self {
        Range { lo, hi }
    }

    /// The range, or an error naming `key` unless `lo <= hi`, both finite.
    fn checked(self, key: &str) -> Result<Self> {
        if self.lo.is_finite() && self.hi.is_finite() && self.lo <= self.hi {
            Ok(self)
        } else {
            Err(Error::key(
                key,
                format!(
                    "must be (lo, hi) with lo <= hi, both finite (got ({}, {}))",
                    self.lo, self.hi
                ),
            ))
        }
    }
}

/// One scenario key drawn over a range (uniformly, or by Latin hypercube).
/// An integer key (`sim.substeps`) takes whole values in `[⌈lo⌉, ⌊hi⌋]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// Dotted scenario key holding a number, or one element of an array
    /// key (`spread.delay_offset_s[2]`).
    pub key: String,
    /// The range.
    pub range: Range,
}

/// How the unit draws are spread over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sampling {
    /// Independent uniform draws.
    #[default]
    Uniform,
    /// Latin hypercube: for each dimension, every one of the `runs` equal
    /// strata holds exactly one run (a keyed permutation of the runs picks
    /// which), uniform inside it.
    LatinHypercube,
}

sph_core::registry! {
    impl Sampling as "sampling" {
        Uniform => "uniform",
        LatinHypercube => "latin-hypercube",
    }
    unknown: crate::error::Error = crate::names::unknown_name;
}

/// A Monte Carlo sweep: `runs` random variations of `scenario`, each run
/// by every scheme of `schemes`. Serialises to JSON (this is what a
/// distributed sweep ships to its workers, with a first index and a count).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The scenario every run starts from.
    pub scenario: Scenario,
    /// The schemes run on every draw, in order (serialised as their names).
    #[serde(with = "crate::names::schemes_text")]
    pub schemes: Vec<SchemeName>,
    /// Number of runs (draws).
    pub runs: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Uniform or Latin hypercube.
    pub sampling: Sampling,
    /// Slope `terrain.slope_deg` drawn in this range, degrees.
    pub slope_deg: Option<Range>,
    /// Payload `robot.payload_kg` drawn in this range, kg.
    pub payload_kg: Option<Range>,
    /// Each motor's `K_m`, `J_m`, `ν`, stiction and Coulomb scales are
    /// multiplied by a factor drawn in `[1 − s, 1 + s]` (`0 <= s < 1`).
    pub motor_spread: f64,
    /// Each motor's delay offset gets an offset drawn in `±d` s (`d >= 0`).
    pub delay_spread_s: f64,
    /// Further scenario keys drawn, each over its range.
    pub vary: Vec<Vary>,
}

/// Dimension of the slope, payload, first scale, first delay offset, first
/// `vary` key.
const DIM_SLOPE: u64 = 0;
const DIM_PAYLOAD: u64 = 1;
const DIM_SCALES: u64 = 2;
const DIM_DELAYS: u64 = 22;

/// The dimension of a `vary` key: FNV-1a of its name, above the fixed ones.
fn key_dim(key: &str) -> u64 {
    let h = key.bytes().fold(0xCBF2_9CE4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
    });
    h | 1 << 63
}

/// The five per-motor scale arrays of `spread`, in dimension order.
pub(crate) const SCALE_KEYS: [&str; 5] = [
    "torque_constant_scale",
    "rotor_inertia_scale",
    "viscous_scale",
    "stiction_scale",
    "coulomb_scale",
];

impl SweepSpec {
    /// `runs` draws of `scenario` under its own scheme, seed 0, nothing
    /// drawn yet.
    pub fn new(scenario: Scenario, runs: usize) -> Self {
        SweepSpec {
            schemes: vec![scenario.controller.scheme],
            scenario,
            runs,
            seed: 0,
            sampling: Sampling::Uniform,
            slope_deg: None,
            payload_kg: None,
            motor_spread: 0.0,
            delay_spread_s: 0.0,
            vary: Vec::new(),
        }
    }

    /// Checks everything before any run starts, naming what is at fault:
    /// the schemes, every range, every `vary` key (it must exist, hold a
    /// number and not be drawn twice), and the scenario at the extremes of
    /// every range (every corner of the drawn keys; the spreads at their
    /// worst).
    pub fn validate(&self) -> Result<()> {
        self.prepare().map(|_| ())
    }

    /// The scenario run `run` runs, exactly as the sweep builds it (the
    /// spec validated first), or why it is refused.
    pub fn scenario(&self, run: usize) -> Result<Scenario> {
        if run >= self.runs {
            return Err(Error::key(
                "run",
                format!("{run} is not below the sweep's {} runs", self.runs),
            ));
        }
        self.prepare()?.draw(run).scenario
    }

    /// The validated spec, with what drawing needs resolved.
    pub(crate) fn prepare(&self) -> Result<Prepared<'_>> {
        if self.schemes.is_empty() {
            return Err(Error::key("schemes", "must not be empty"));
        }
        self.scenario.validate()?;
        let slope = self.slope_deg.map(|r| r.checked("slope_deg")).transpose()?;
        let payload = self
            .payload_kg
            .map(|r| r.checked("payload_kg"))
            .transpose()?;
        if !(self.motor_spread.is_finite() && (0.0..1.0).contains(&self.motor_spread)) {
            return Err(Error::key(
                "motor_spread",
                format!("must be in [0, 1) (got {})", self.motor_spread),
            ));
        }
        if !(self.delay_spread_s.is_finite() && self.delay_spread_s >= 0.0) {
            return Err(Error::key(
                "delay_spread_s",
                format!("must be >= 0 (got {})", self.delay_spread_s),
            ));
        }
        let mut keys: Vec<(NumberKey, Range)> = Vec::with_capacity(self.vary.len());
        for v in &self.vary {
            let k = self.scenario.number_key(&v.key)?;
            let mut r = v.range.checked(&v.key)?;
            if k.is_integer() {
                r = Range::new(r.lo.ceil(), r.hi.floor());
                if r.lo > r.hi {
                    return Err(Error::key(
                        &v.key,
                        format!(
                            "holds a whole number: ({}, {}) contains none",
                            v.range.lo, v.range.hi
                        ),
                    ));
                }
            }
            let conflict = |other: &str| Error::key(&v.key, format!("is already drawn by {other}"));
            if keys.iter().any(|(q, _)| q.key() == v.key) {
                return Err(Error::key(&v.key, "is given twice"));
            }
            let base = v.key.split('[').next().unwrap_or_default();
            if slope.is_some() && base == "terrain.slope_deg" {
                return Err(conflict("slope_deg"));
            }
            if payload.is_some() && base == "robot.payload_kg" {
                return Err(conflict("payload_kg"));
            }
            let is_scale = SCALE_KEYS.iter().any(|s| base == format!("spread.{s}"));
            if self.motor_spread > 0.0 && is_scale {
                return Err(conflict("motor_spread"));
            }
            if self.delay_spread_s > 0.0 && base == "spread.delay_offset_s" {
                return Err(conflict("delay_spread_s"));
            }
            keys.push((k, r));
        }
        let table = if keys.is_empty() {
            None
        } else {
            Some(self.scenario.to_table()?)
        };
        let n = self.runs as u64;
        let lhs = |dim: u64| {
            (self.sampling == Sampling::LatinHypercube && n > 0)
                .then(|| Permutation::new(n, self.seed, dim))
        };
        let p = Prepared {
            spec: self,
            slope: slope.map(|r| (r, lhs(DIM_SLOPE))),
            payload: payload.map(|r| (r, lhs(DIM_PAYLOAD))),
            scale_perms: (0..20).map(|j| lhs(DIM_SCALES + j)).collect(),
            delay_perms: (0..4).map(|j| lhs(DIM_DELAYS + j)).collect(),
            keys: keys
                .into_iter()
                .map(|(k, r)| {
                    let p = lhs(key_dim(k.key()));
                    (k, r, p)
                })
                .collect(),
            table,
        };
        p.check_extremes()?;
        Ok(p)
    }
}

/// A validated spec with its keys resolved and its permutations keyed.
pub(crate) struct Prepared<'a> {
    pub(crate) spec: &'a SweepSpec,
    slope: Option<(Range, Option<Permutation>)>,
    payload: Option<(Range, Option<Permutation>)>,
    scale_perms: Vec<Option<Permutation>>,
    delay_perms: Vec<Option<Permutation>>,
    pub(crate) keys: Vec<(NumberKey, Range, Option<Permutation>)>,
    table: Option<toml::Table>,
}

/// Where in `[0, 1)` draw `run` of dimension `dim` falls.
fn unit_draw(seed: u64, run: u64, dim: u64, perm: Option<&Permutation>, runs: u64) -> f64 {
    let u = unit(seed, run, dim);
    match perm {
        Some(p) => (p.apply(run) as f64 + u) / runs as f64,
        None => u,
    }
}

/// `u ∈ [0, 1)` mapped onto `r` (a whole value for an integer key).
fn in_range(r: Range, u: f64, integer: bool) -> f64 {
    if integer {
        (r.lo + (u * (r.hi - r.lo + 1.0)).floor()).min(r.hi)
    } else {
        r.lo + (r.hi - r.lo) * u
    }
}

/// One run's scenario, or why it cannot be built, and the drawn key values.
pub(crate) struct Drawn {
    /// The scenario of the run (validated), or the refusal.
    pub(crate) scenario: Result<Scenario>,
    /// The value of each `vary` key, in order.
    pub(crate) values: Vec<f64>,
}

impl Prepared<'_> {
    /// The scenario of `run`, built from fixed values: `keys` for the vary
    /// keys, and the slope, payload, scale factors and delay offsets given.
    fn build(
        &self,
        slope: Option<f64>,
        payload: Option<f64>,
        factors: &[f64; 20],
        offsets: &[f64; 4],
        values: &[f64],
    ) -> Result<Scenario> {
        let mut s = match &self.table {
            Some(t) => {
                let mut t = t.clone();
                for ((k, _, _), v) in self.keys.iter().zip(values) {
                    k.set(&mut t, *v);
                }
                Scenario::from_table(t)?
            }
            None => self.spec.scenario.clone(),
        };
        if let Some(x) = slope {
            s.terrain.slope_deg = x;
        }
        if let Some(x) = payload {
            s.robot.payload_kg = x;
        }
        let sp = &mut s.spread;
        let scales = [
            &mut sp.torque_constant_scale,
            &mut sp.rotor_inertia_scale,
            &mut sp.viscous_scale,
            &mut sp.stiction_scale,
            &mut sp.coulomb_scale,
        ];
        for (f, arr) in scales.into_iter().enumerate() {
            for (m, x) in arr.iter_mut().enumerate() {
                *x *= factors[4 * f + m];
            }
        }
        for (x, d) in sp.delay_offset_s.iter_mut().zip(offsets) {
            *x += d;
        }
        s.validate()?;
        Ok(s)
    }

    /// Draw `run` (any index below `runs`; chunks need nothing else).
    pub(crate) fn draw(&self, run: usize) -> Drawn {
        let spec = self.spec;
        let (seed, i, n) = (spec.seed, run as u64, spec.runs as u64);
        let one = |dim: u64, perm: &Option<Permutation>| unit_draw(seed, i, dim, perm.as_ref(), n);
        let slope = self
            .slope
            .as_ref()
            .map(|(r, p)| in_range(*r, one(DIM_SLOPE, p), false));
        let payload = self
            .payload
            .as_ref()
            .map(|(r, p)| in_range(*r, one(DIM_PAYLOAD, p), false));
        let mut factors = [1.0; 20];
        if spec.motor_spread > 0.0 {
            let r = Range::new(1.0 - spec.motor_spread, 1.0 + spec.motor_spread);
            for (j, f) in factors.iter_mut().enumerate() {
                *f = in_range(r, one(DIM_SCALES + j as u64, &self.scale_perms[j]), false);
            }
        }
        let mut offsets = [0.0; 4];
        if spec.delay_spread_s > 0.0 {
            let r = Range::new(-spec.delay_spread_s, spec.delay_spread_s);
            for (j, d) in offsets.iter_mut().enumerate() {
                *d = in_range(r, one(DIM_DELAYS + j as u64, &self.delay_perms[j]), false);
            }
        }
        let values: Vec<f64> = self
            .keys
            .iter()
            .map(|(k, r, p)| in_range(*r, one(key_dim(k.key()), p), k.is_integer()))
            .collect();
        Drawn {
            scenario: self.build(slope, payload, &factors, &offsets, &values),
            values,
        }
    }

    /// Refuses a spec whose ranges reach scenarios the engine refuses: every
    /// corner of the drawn keys (slope, payload, `vary`; each key alone at
    /// both ends when there are more than 10), then the spreads at their
    /// worst (every factor low, every factor high, stiction low with
    /// Coulomb high; every delay offset at −d, at +d).
    fn check_extremes(&self) -> Result<()> {
        let mut ranges: Vec<(String, Range)> = Vec::new();
        if let Some((r, _)) = self.slope {
            ranges.push(("slope_deg".into(), r));
        }
        if let Some((r, _)) = self.payload {
            ranges.push(("payload_kg".into(), r));
        }
        for (k, r, _) in &self.keys {
            ranges.push((k.key().to_string(), *r));
        }
        let k = ranges.len();
        let base: Vec<f64> = self
            .keys
            .iter()
            .map(|(key, r, _)| in_range(*r, 0.5, key.is_integer()))
            .collect();
        let corner = |bits: &dyn Fn(usize) -> Option<bool>| -> Result<()> {
            let pick = |j: usize, r: Range, mid: f64| match bits(j) {
                Some(false) => r.lo,
                Some(true) => r.hi,
                None => mid,
            };
            let mut j = 0;
            let slope = self.slope.map(|(r, _)| {
                let v = pick(j, r, 0.5 * (r.lo + r.hi));
                j += 1;
                v
            });
            let payload = self.payload.map(|(r, _)| {
                let v = pick(j, r, 0.5 * (r.lo + r.hi));
                j += 1;
                v
            });
            let values: Vec<f64> = self
                .keys
                .iter()
                .zip(&base)
                .enumerate()
                .map(|(q, ((_, r, _), mid))| pick(j + q, *r, *mid))
                .collect();
            self.build(slope, payload, &[1.0; 20], &[0.0; 4], &values)
                .map(|_| ())
        };
        if k <= 10 {
            for c in 0..(1usize << k) {
                corner(&|j| Some(c >> j & 1 == 1))?;
            }
        } else {
            for j in 0..k {
                for end in [false, true] {
                    corner(&|q| (q == j).then_some(end))?;
                }
            }
        }
        let s = self.spec.motor_spread;
        if s > 0.0 {
            let (lo, hi) = (1.0 - s, 1.0 + s);
            let mut mixed = [lo; 20];
            mixed[16..].fill(hi); // Coulomb high, stiction (12..16) low
            for f in [[lo; 20], [hi; 20], mixed] {
                self.build(None, None, &f, &[0.0; 4], &base).map_err(|e| {
                    Error::key(
                        "motor_spread",
                        format!("{s} reaches a refused scenario: {e}"),
                    )
                })?;
            }
        }
        let d = self.spec.delay_spread_s;
        if d > 0.0 {
            for o in [[-d; 4], [d; 4]] {
                self.build(None, None, &[1.0; 20], &o, &base).map_err(|e| {
                    Error::key(
                        "delay_spread_s",
                        format!("{d} reaches a refused scenario: {e}"),
                    )
                })?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> SweepSpec {
        let mut s = SweepSpec::new(Scenario::paper(), 40);
        s.seed = 3;
        s.slope_deg = Some(Range::new(0.0, 20.0));
        s.motor_spread = 0.1;
        s.vary = vec![
            Vary {
                key: "terrain.ascent_heading_deg".into(),
                range: Range::new(0.0, 360.0),
            },
            Vary {
                key: "sim.substeps".into(),
                range: Range::new(9.5, 12.0),
            },
        ];
        s
    }

    #[test]
    fn draws_stay_in_their_ranges_and_depend_on_the_run_only() {
        let s = spec();
        let p = s.prepare().unwrap();
        for i in 0..s.runs {
            let d = p.draw(i);
            let sc = d.scenario.unwrap();
            assert!((0.0..=20.0).contains(&sc.terrain.slope_deg));
            assert_eq!(sc.terrain.ascent_heading_deg, d.values[0]);
            assert!((0.0..360.0).contains(&d.values[0]));
            assert!([10.0, 11.0, 12.0].contains(&d.values[1]), "{}", d.values[1]);
            assert_eq!(f64::from(sc.sim.substeps), d.values[1]);
            for x in sc.spread.stiction_scale {
                assert!((0.9..=1.1).contains(&x));
            }
            // The same run drawn again, by another preparation, is the same.
            assert_eq!(s.prepare().unwrap().draw(i).values, d.values);
        }
        // One more drawn quantity, or the keys in another order, leaves the
        // others' draws alone.
        let mut swapped = s.clone();
        swapped.vary.reverse();
        let w = swapped.prepare().unwrap();
        for i in 0..5 {
            let (a, mut b) = (p.draw(i).values, w.draw(i).values);
            b.reverse();
            assert_eq!(a, b);
        }
        let mut more = s.clone();
        more.payload_kg = Some(Range::new(0.0, 3.0));
        let q = more.prepare().unwrap();
        for i in 0..5 {
            let (a, b) = (p.draw(i), q.draw(i));
            assert_eq!(a.values, b.values);
            let (a, b) = (a.scenario.unwrap(), b.scenario.unwrap());
            assert_eq!(a.terrain, b.terrain);
            assert_eq!(a.spread, b.spread);
        }
    }

    #[test]
    fn latin_hypercube_fills_every_stratum_once() {
        let mut s = spec();
        s.sampling = Sampling::LatinHypercube;
        let p = s.prepare().unwrap();
        let n = s.runs;
        let mut slope = vec![0; n];
        let mut heading = vec![0; n];
        for i in 0..n {
            let d = p.draw(i);
            let sc = d.scenario.unwrap();
            slope[(sc.terrain.slope_deg / 20.0 * n as f64) as usize] += 1;
            heading[(d.values[0] / 360.0 * n as f64) as usize] += 1;
        }
        assert!(slope.iter().all(|c| *c == 1), "{slope:?}");
        assert!(heading.iter().all(|c| *c == 1), "{heading:?}");
    }

    #[test]
    fn bad_specs_name_what_is_at_fault() {
        type Edit = fn(&mut SweepSpec);
        let cases: &[(Edit, &str)] = &[
            (|s| s.schemes.clear(), "schemes: must not be empty"),
            (
                |s| s.slope_deg = Some(Range::new(10.0, 5.0)),
                "slope_deg: must be (lo, hi)",
            ),
            (
                |s| s.slope_deg = Some(Range::new(0.0, 80.0)),
                "terrain.slope_deg: must be in [0, 45]",
            ),
            (
                |s| s.payload_kg = Some(Range::new(f64::NAN, 1.0)),
                "payload_kg: must be (lo, hi)",
            ),
            (|s| s.motor_spread = 1.5, "motor_spread: must be in [0, 1)"),
            (
                |s| s.motor_spread = 0.6,
                "motor_spread: 0.6 reaches a refused scenario",
            ),
            (|s| s.delay_spread_s = -1.0, "delay_spread_s: must be >= 0"),
            (
                |s| s.delay_spread_s = 0.1,
                "delay_spread_s: 0.1 reaches a refused scenario",
            ),
            (
                |s| s.vary[0].key = "terrain.nope".into(),
                "terrain.nope: unknown key",
            ),
            (
                |s| s.vary[0].key = "controller.scheme".into(),
                "controller.scheme: holds a string",
            ),
            (
                |s| s.vary[1].key = "terrain.ascent_heading_deg".into(),
                "terrain.ascent_heading_deg: is given twice",
            ),
            (
                |s| s.vary[0].key = "terrain.slope_deg".into(),
                "terrain.slope_deg: is already drawn by slope_deg",
            ),
            (
                |s| s.vary[0].key = "spread.coulomb_scale[1]".into(),
                "spread.coulomb_scale[1]: is already drawn by motor_spread",
            ),
            (
                |s| s.vary[1].range = Range::new(10.2, 10.8),
                "sim.substeps: holds a whole number",
            ),
            (
                |s| s.vary[1].range = Range::new(0.0, 10.0),
                "sim.substeps: must be in [1, 1000]",
            ),
            (
                |s| s.vary[0].range = Range::new(1.0, f64::INFINITY),
                "terrain.ascent_heading_deg: must be (lo, hi)",
            ),
        ];
        for (edit, want) in cases {
            let want = *want;
            let mut s = spec();
            edit(&mut s);
            let e = s.validate().unwrap_err().to_string();
            assert!(e.starts_with(want), "got {e:?}, want {want:?}");
            assert!(!e.contains('\n'));
        }
        spec().validate().unwrap();
        // A shipped spec names its schemes as text, read at the edge.
        let mut json = serde_json::to_value(spec()).unwrap();
        json["schemes"] = serde_json::json!(["pid"]);
        let e = serde_json::from_value::<SweepSpec>(json)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("controller.scheme: unknown scheme `pid`"),
            "{e}"
        );
    }
}
