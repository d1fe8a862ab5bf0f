//! The JSON text of the per-sample messages, written straight into the
//! reused batch buffers the MCAP writer takes them from: keys are this crate's own
//! identifiers (written as they are, no escaping pass), numbers through serde_json's own
//! formatter (the same digits as `serde_json::to_writer`: shortest
//! round-trip, non-finite as `null`). A message type implements
//! [`WriteJson`]; the rare messages go through serde.

use serde_json::ser::{CompactFormatter, Formatter};

/// A message that writes its own JSON text.
pub(super) trait WriteJson {
    /// Appends the message as one JSON object to `out`.
    fn write_json(&self, out: &mut Vec<u8>);
}

/// An object being written: `{`, then `"key":value` pairs, then `}`.
pub(super) struct Obj<'a> {
    out: &'a mut Vec<u8>,
    first: bool,
}

impl<'a> Obj<'a> {
    /// Starts an object.
    pub(super) fn new(out: &'a mut Vec<u8>) -> Self {
        out.push(b'{');
        Obj { out, first: true }
    }

    fn key(&mut self, key: &str) {
        debug_assert!(key.bytes().all(|b| b != b'"' && b != b'\\' && b >= 0x20));
        if !self.first {
            self.out.push(b',');
        }
        self.first = false;
        self.out.push(b'"');
        self.out.extend_from_slice(key.as_bytes());
        self.out.extend_from_slice(b"\":");
    }

    /// A number (`null` if not finite, as serde_json writes it).
    pub(super) fn num(&mut self, key: &str, x: f64) -> &mut Self {
        self.key(key);
        if x.is_finite() {
            // Writing to a Vec cannot fail.
            let _ = CompactFormatter.write_f64(self.out, x);
        } else {
            self.out.extend_from_slice(b"null");
        }
        self
    }

    /// An integer.
    pub(super) fn int(&mut self, key: &str, x: i64) -> &mut Self {
        self.key(key);
        let _ = CompactFormatter.write_i64(self.out, x);
        self
    }

    /// A string of this crate's own (no character that needs escaping).
    pub(super) fn str(&mut self, key: &str, s: &str) -> &mut Self {
        debug_assert!(s.bytes().all(|b| b != b'"' && b != b'\\' && b >= 0x20));
        self.key(key);
        self.out.push(b'"');
        self.out.extend_from_slice(s.as_bytes());
        self.out.push(b'"');
        self
    }

    /// A nested object, written by `f`.
    pub(super) fn obj(&mut self, key: &str, f: impl FnOnce(&mut Obj<'_>)) -> &mut Self {
        self.key(key);
        let mut inner = Obj::new(self.out);
        f(&mut inner);
        inner.end();
        self
    }

    /// Closes the object.
    pub(super) fn end(&mut self) {
        self.out.push(b'}');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text parses back to what serde_json writes for the same values,
    /// digit for digit.
    #[test]
    fn the_same_text_as_serde_json() {
        let xs = [0.1 + 0.2, -1e-300, 1e21, 3.0, f64::NAN, f64::INFINITY, -0.0];
        for x in xs {
            let mut out = Vec::new();
            Obj::new(&mut out)
                .num("t_s", x)
                .int("counts", -7)
                .str("frame_id", "slope")
                .obj("p", |o| {
                    o.num("x", x);
                })
                .end();
            let want =
                serde_json::json!({"t_s": x, "counts": -7, "frame_id": "slope", "p": {"x": x}});
            let got: serde_json::Value = serde_json::from_slice(&out).unwrap();
            assert_eq!(got, want, "{}", String::from_utf8_lossy(&out));
            let num = serde_json::to_string(&x).unwrap();
            assert!(String::from_utf8_lossy(&out).starts_with(&format!("{{\"t_s\":{num},")));
        }
    }
}
