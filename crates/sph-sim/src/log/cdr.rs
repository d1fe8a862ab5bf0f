//! CDR, the ROS 2 message encoding (OMG XCDR1, little-endian, as `rmw`
//! writes it): a 4-byte encapsulation header `00 01 00 00`, then the
//! fields in order, each primitive aligned to its own size counted from
//! the end of the header; strings as a `uint32` length (with the
//! terminating NUL), the bytes and the NUL; sequences as a `uint32` count
//! and the elements.
//!
//! [`Writer`] writes messages straight into a reused buffer (no
//! allocation per message). [`decode`] reads any message whose `ros2msg`
//! definition it is given (the text in the MCAP schema record, dependent
//! definitions after `===` lines with `MSG: pkg/Type` headers) into its
//! numeric leaves.

use std::collections::BTreeMap;

/// The XCDR1 little-endian encapsulation header.
pub(crate) const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A CDR message being written at the end of a buffer.
pub(crate) struct Writer<'a> {
    out: &'a mut Vec<u8>,
    /// Where the body starts (alignment is counted from here).
    origin: usize,
}

impl<'a> Writer<'a> {
    /// Starts a message: appends the encapsulation header.
    pub(crate) fn new(out: &'a mut Vec<u8>) -> Self {
        out.extend_from_slice(&HEADER);
        let origin = out.len();
        Writer { out, origin }
    }

    fn align(&mut self, n: usize) {
        let pad = (n - (self.out.len() - self.origin) % n) % n;
        self.out.resize(self.out.len() + pad, 0);
    }

    /// A `uint8` (or `bool`, `byte`).
    pub(crate) fn u8(&mut self, x: u8) -> &mut Self {
        self.out.push(x);
        self
    }

    /// A `uint32`.
    pub(crate) fn u32(&mut self, x: u32) -> &mut Self {
        self.align(4);
        self.out.extend_from_slice(&x.to_le_bytes());
        self
    }

    /// An `int32`.
    pub(crate) fn i32(&mut self, x: i32) -> &mut Self {
        self.align(4);
        self.out.extend_from_slice(&x.to_le_bytes());
        self
    }

    /// An `int64`.
    pub(crate) fn i64(&mut self, x: i64) -> &mut Self {
        self.align(8);
        self.out.extend_from_slice(&x.to_le_bytes());
        self
    }

    /// A `float64`.
    pub(crate) fn f64(&mut self, x: f64) -> &mut Self {
        self.align(8);
        self.out.extend_from_slice(&x.to_le_bytes());
        self
    }

    /// A `string`.
    pub(crate) fn str(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32 + 1);
        self.out.extend_from_slice(s.as_bytes());
        self.out.push(0);
        self
    }

    /// A `string[]`.
    pub(crate) fn strs(&mut self, s: &[&str]) -> &mut Self {
        self.u32(s.len() as u32);
        for x in s {
            self.str(x);
        }
        self
    }

    /// A `float64[]`.
    pub(crate) fn f64s(&mut self, xs: &[f64]) -> &mut Self {
        self.u32(xs.len() as u32);
        for &x in xs {
            self.f64(x);
        }
        self
    }

    /// A `uint32` sequence count (the elements follow).
    pub(crate) fn count(&mut self, n: usize) -> &mut Self {
        self.u32(n as u32)
    }

    /// A `builtin_interfaces/Time` stamp then a frame id: a `std_msgs/Header`.
    pub(crate) fn header(&mut self, ns: u64, frame_id: &str) -> &mut Self {
        self.i32((ns / 1_000_000_000) as i32)
            .u32((ns % 1_000_000_000) as u32)
            .str(frame_id)
    }
}

/// One field of a message definition.
#[derive(Debug, Clone)]
struct Field {
    name: String,
    /// Primitive name or the full `pkg/Type` name of a nested message.
    ty: String,
    array: Array,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Array {
    None,
    /// `T[]` or `T[<=N]`: a count first.
    Unbounded,
    /// `T[N]`: exactly N elements, no count.
    Fixed(usize),
}

/// Message definitions by full name (`pkg/Type`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Definitions {
    main: Vec<Field>,
    deps: BTreeMap<String, Vec<Field>>,
}

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "float32", "float64", "string", "wstring",
];

/// The package of a full type name `pkg/Type` or `pkg/msg/Type`.
fn package(full: &str) -> &str {
    full.split('/').next().unwrap_or("")
}

/// `pkg/msg/Type` as `pkg/Type`.
fn short_name(full: &str) -> String {
    let parts: Vec<&str> = full.split('/').collect();
    match parts.as_slice() {
        [p, "msg", t] => format!("{p}/{t}"),
        _ => full.to_string(),
    }
}

fn parse_fields(text: &str, pkg: &str) -> Result<Vec<Field>, String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut it = line.split_whitespace();
        let (Some(ty), Some(name)) = (it.next(), it.next()) else {
            return Err(format!("bad field line `{line}`"));
        };
        // A constant (`TYPE NAME=VALUE`) takes no room in a message.
        if name.contains('=') || it.next().is_some_and(|t| t.starts_with('=')) {
            continue;
        }
        let (base, array) = match ty.find('[') {
            None => (ty, Array::None),
            Some(i) => {
                let inner = ty[i + 1..].trim_end_matches(']');
                let array = if inner.is_empty() || inner.starts_with("<=") {
                    Array::Unbounded
                } else {
                    Array::Fixed(
                        inner
                            .parse()
                            .map_err(|_| format!("bad array size in `{ty}`"))?,
                    )
                };
                (&ty[..i], array)
            }
        };
        // Bounded strings (`string<=N`) are strings.
        let base = base.split("<=").next().unwrap_or(base);
        let ty = if PRIMITIVES.contains(&base) {
            base.to_string()
        } else if base == "Header" {
            "std_msgs/Header".to_string()
        } else if base.contains('/') {
            short_name(base)
        } else {
            format!("{pkg}/{base}")
        };
        out.push(Field {
            name: name.to_string(),
            ty,
            array,
        });
    }
    Ok(out)
}

impl Definitions {
    /// Parses a `ros2msg` schema of type `name` (`pkg/msg/Type`).
    pub(crate) fn parse(name: &str, text: &str) -> Result<Self, String> {
        let mut sections = Vec::new();
        let mut current = (short_name(name), String::new());
        for line in text.lines() {
            if line.starts_with("===") && line.trim().chars().all(|c| c == '=') {
                sections.push(std::mem::take(&mut current));
                continue;
            }
            if let Some(dep) = line.trim().strip_prefix("MSG:") {
                if current.1.trim().is_empty() {
                    current.0 = short_name(dep.trim());
                    continue;
                }
            }
            current.1.push_str(line);
            current.1.push('\n');
        }
        sections.push(current);
        let mut defs = Definitions::default();
        for (i, (ty, body)) in sections.iter().enumerate() {
            let fields = parse_fields(body, package(ty))?;
            if i == 0 {
                defs.main = fields;
            } else {
                defs.deps.insert(ty.clone(), fields);
            }
        }
        Ok(defs)
    }

    /// Decodes one CDR message: every numeric leaf as (`a.b.c`, value),
    /// array elements as `name.0`, `name.1`, ...; booleans 0/1; strings
    /// skipped.
    pub(crate) fn decode(&self, data: &[u8], out: &mut Vec<(String, f64)>) -> Result<(), String> {
        if data.len() < 4 || data[0] != 0 || data[1] != 1 {
            return Err("not little-endian CDR (encapsulation header)".to_string());
        }
        let mut r = Reader { data, pos: 4 };
        self.fields(&self.main, "", &mut r, out, 0)
    }

    fn fields(
        &self,
        fields: &[Field],
        prefix: &str,
        r: &mut Reader,
        out: &mut Vec<(String, f64)>,
        depth: usize,
    ) -> Result<(), String> {
        if depth > 32 {
            return Err("message definitions nest too deep".to_string());
        }
        for f in fields {
            let key = if prefix.is_empty() {
                f.name.clone()
            } else {
                format!("{prefix}.{}", f.name)
            };
            let n = match f.array {
                Array::None => {
                    self.value(&f.ty, &key, r, out, depth)?;
                    continue;
                }
                Array::Unbounded => r.u32()? as usize,
                Array::Fixed(n) => n,
            };
            if n > r.data.len() {
                return Err(format!("`{key}`: count {n} past the message's end"));
            }
            for i in 0..n {
                self.value(&f.ty, &format!("{key}.{i}"), r, out, depth)?;
            }
        }
        Ok(())
    }

    fn value(
        &self,
        ty: &str,
        key: &str,
        r: &mut Reader,
        out: &mut Vec<(String, f64)>,
        depth: usize,
    ) -> Result<(), String> {
        let x = match ty {
            "bool" | "byte" | "uint8" | "char" => r.take(1, 1)?[0] as f64,
            "int8" => r.take(1, 1)?[0] as i8 as f64,
            "int16" => i16::from_le_bytes(r.array::<2>()?) as f64,
            "uint16" => u16::from_le_bytes(r.array::<2>()?) as f64,
            "int32" => i32::from_le_bytes(r.array::<4>()?) as f64,
            "uint32" => u32::from_le_bytes(r.array::<4>()?) as f64,
            "int64" => i64::from_le_bytes(r.array::<8>()?) as f64,
            "uint64" => u64::from_le_bytes(r.array::<8>()?) as f64,
            "float32" => f32::from_le_bytes(r.array::<4>()?) as f64,
            "float64" => f64::from_le_bytes(r.array::<8>()?),
            "string" => {
                let n = r.u32()? as usize;
                r.take(n, 1)?;
                return Ok(());
            }
            "wstring" => {
                let n = r.u32()? as usize;
                r.take(n.saturating_mul(4), 1)?;
                return Ok(());
            }
            nested => {
                let fields = self
                    .deps
                    .get(nested)
                    .ok_or_else(|| format!("no definition of `{nested}` in the schema"))?;
                return self.fields(fields, key, r, out, depth + 1);
            }
        };
        out.push((key.to_string(), x));
        Ok(())
    }
}

struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize, align: usize) -> Result<&[u8], String> {
        let body = self.pos - 4;
        self.pos += (align - body % align) % align;
        let end = self.pos.checked_add(n).filter(|&e| e <= self.data.len());
        let end = end.ok_or_else(|| "message ends early".to_string())?;
        let s = &self.data[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.take(N, N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }

    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Alignment counts from the end of the encapsulation header: a
    /// `float64` after a 5-byte string lands at body offset 16.
    #[test]
    fn fields_are_aligned_from_the_body_start() {
        let mut buf = Vec::new();
        Writer::new(&mut buf).str("abcd").f64(1.5).u8(7).i32(-2);
        let mut want = HEADER.to_vec();
        want.extend_from_slice(&5u32.to_le_bytes());
        want.extend_from_slice(b"abcd\0");
        want.extend_from_slice(&[0; 7]);
        want.extend_from_slice(&1.5f64.to_le_bytes());
        want.push(7);
        want.extend_from_slice(&[0; 3]);
        want.extend_from_slice(&(-2i32).to_le_bytes());
        assert_eq!(buf, want);
        let defs =
            Definitions::parse("p/msg/T", "string s\nfloat64 x\nuint8 b\nint32 i\n").unwrap();
        let mut out = Vec::new();
        defs.decode(&buf, &mut out).unwrap();
        let names: Vec<&str> = out.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(names, ["x", "b", "i"]);
        assert_eq!(
            out.iter().map(|p| p.1).collect::<Vec<_>>(),
            [1.5, 7.0, -2.0]
        );
        assert!(defs.decode(&buf[..buf.len() - 1], &mut out).is_err());
    }
}
