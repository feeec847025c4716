//! Byte format of a saved FMU state: versioned, little-endian, pointer-free, so that a state serialised in one
//! process continues bit for bit in another.
//!
//! Layout: magic `BPCSTATE`, format version (u32), model name (u32 length + UTF-8), resource hash (u64),
//! then the fields in the order the writer wrote them (f64 as IEEE-754 bits), then a FNV-1a checksum (u64) of
//! everything before it.
use super::error::CosimError;

const MAGIC: &[u8; 8] = b"BPCSTATE";
/// Version of the byte format; bump when the layout of any model's state changes.
pub const STATE_FORMAT_VERSION: u32 = 1;

/// FNV-1a 64-bit hash (stable across processes and builds).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Writes a state.
pub struct StateWriter {
    buf: Vec<u8>,
}

impl StateWriter {
    /// Starts a state of `model` whose robot data hashes to `resource_hash`.
    pub fn new(model: &str, resource_hash: u64) -> Self {
        let mut w = StateWriter {
            buf: Vec::with_capacity(4096),
        };
        w.buf.extend_from_slice(MAGIC);
        w.u32(STATE_FORMAT_VERSION);
        w.u32(model.len() as u32);
        w.buf.extend_from_slice(model.as_bytes());
        w.u64(resource_hash);
        w
    }
    pub fn u32(&mut self, x: u32) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    pub fn bool(&mut self, x: bool) {
        self.buf.push(x as u8);
    }
    pub fn f64s(&mut self, xs: &[f64]) {
        self.u32(xs.len() as u32);
        xs.iter().for_each(|x| self.f64(*x));
    }
    pub fn i32s(&mut self, xs: &[i32]) {
        self.u32(xs.len() as u32);
        xs.iter()
            .for_each(|x| self.buf.extend_from_slice(&x.to_le_bytes()));
    }
    pub fn bools(&mut self, xs: &[bool]) {
        self.u32(xs.len() as u32);
        xs.iter().for_each(|x| self.bool(*x));
    }
    /// Appends the checksum and returns the bytes.
    pub fn finish(mut self) -> Vec<u8> {
        let c = fnv1a(&self.buf);
        self.u64(c);
        self.buf
    }
}

/// Reads a state, checking magic, version, model, resource hash and checksum first.
pub struct StateReader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> StateReader<'a> {
    /// Opens `bytes` as a state of `model` with robot data hashing to `resource_hash`.
    pub fn new(bytes: &'a [u8], model: &str, resource_hash: u64) -> Result<Self, CosimError> {
        let bad = |m: String| CosimError::BadState(m);
        if bytes.len() < MAGIC.len() + 4 + 4 + 8 + 8 || &bytes[..8] != MAGIC {
            return Err(bad(format!(
                "not a biped-cosim FMU state ({} bytes, wrong magic or too short)",
                bytes.len()
            )));
        }
        let body = &bytes[..bytes.len() - 8];
        let stored = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
        if fnv1a(body) != stored {
            return Err(bad(format!("checksum mismatch over {} bytes", bytes.len())));
        }
        let mut r = StateReader { buf: body, pos: 8 };
        let version = r.u32()?;
        if version != STATE_FORMAT_VERSION {
            return Err(bad(format!(
                "format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
            )));
        }
        let n = r.u32()? as usize;
        let name = r.take(n)?;
        if name != model.as_bytes() {
            return Err(bad(format!(
                "state of model {:?}, this is {model}",
                String::from_utf8_lossy(name)
            )));
        }
        let h = r.u64()?;
        if h != resource_hash {
            return Err(bad(format!("state made with other robot data (hash {h:016x}, this instance {resource_hash:016x})")));
        }
        Ok(r)
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], CosimError> {
        if self.pos + n > self.buf.len() {
            return Err(CosimError::BadState(format!(
                "truncated at byte {} (need {n} more of {})",
                self.pos,
                self.buf.len()
            )));
        }
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn u32(&mut self) -> Result<u32, CosimError> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    pub fn u64(&mut self) -> Result<u64, CosimError> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn f64(&mut self) -> Result<f64, CosimError> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn bool(&mut self) -> Result<bool, CosimError> {
        Ok(self.take(1)?[0] != 0)
    }
    fn len(&mut self, expected: usize) -> Result<usize, CosimError> {
        let n = self.u32()? as usize;
        if n != expected {
            return Err(CosimError::BadState(format!(
                "array of {n} values, expected {expected}"
            )));
        }
        Ok(n)
    }
    pub fn f64s(&mut self, expected: usize) -> Result<Vec<f64>, CosimError> {
        let n = self.len(expected)?;
        (0..n).map(|_| self.f64()).collect()
    }
    pub fn i32s(&mut self, expected: usize) -> Result<Vec<i32>, CosimError> {
        let n = self.len(expected)?;
        (0..n)
            .map(|_| {
                Ok(i32::from_le_bytes(
                    self.take(4)?.try_into().expect("4 bytes"),
                ))
            })
            .collect()
    }
    pub fn bools(&mut self, expected: usize) -> Result<Vec<bool>, CosimError> {
        let n = self.len(expected)?;
        (0..n).map(|_| self.bool()).collect()
    }
    /// Fails unless every byte was read.
    pub fn end(&self) -> Result<(), CosimError> {
        if self.pos != self.buf.len() {
            return Err(CosimError::BadState(format!(
                "{} trailing bytes",
                self.buf.len() - self.pos
            )));
        }
        Ok(())
    }
}
