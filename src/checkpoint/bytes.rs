//! A little-endian byte writer and a reader that reports truncation with
//! the byte offset and what it was reading, never a panic.

use nalgebra::Vector3;

/// Appends values to a byte buffer.
#[derive(Debug, Default)]
pub struct Writer {
    /// The bytes so far.
    pub bytes: Vec<u8>,
}

impl Writer {
    /// `u8`.
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    /// `u32`.
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// `u64`.
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// `f64`, bit for bit.
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    /// A length.
    pub fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }
    /// A string.
    pub fn str(&mut self, s: &str) {
        self.len(s.len());
        self.bytes.extend_from_slice(s.as_bytes());
    }
    /// `[f64]`.
    pub fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        for x in v {
            self.f64(*x);
        }
    }
    /// `[u32]`.
    pub fn u32s(&mut self, v: &[u32]) {
        self.len(v.len());
        for x in v {
            self.u32(*x);
        }
    }
    /// `[u64]`.
    pub fn u64s(&mut self, v: &[u64]) {
        self.len(v.len());
        for x in v {
            self.u64(*x);
        }
    }
    /// `[bool]`.
    pub fn bools(&mut self, v: &[bool]) {
        self.len(v.len());
        for x in v {
            self.u8(u8::from(*x));
        }
    }
    /// A vector.
    pub fn vec3(&mut self, v: &Vector3<f64>) {
        for k in 0..3 {
            self.f64(v[k]);
        }
    }
    /// `[Vector3]`.
    pub fn vec3s(&mut self, v: &[Vector3<f64>]) {
        self.len(v.len());
        for x in v {
            self.vec3(x);
        }
    }
}

/// Reads values back; every read names what it reads for the error.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

/// A read error: the offset and what was being read.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError(pub String);

impl<'a> Reader<'a> {
    /// Read `bytes` from the start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }
    /// Move to byte `at` (at most the end).
    pub fn skip_to(&mut self, at: usize) {
        self.at = at.min(self.bytes.len());
    }
    /// Bytes read so far.
    pub fn position(&self) -> usize {
        self.at
    }
    /// Whether every byte has been read.
    pub fn at_end(&self) -> bool {
        self.at == self.bytes.len()
    }
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], ReadError> {
        if self.bytes.len() - self.at < n {
            return Err(ReadError(format!(
                "truncated at byte {} of {} (reading {what})",
                self.at,
                self.bytes.len()
            )));
        }
        let s = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    /// `u8`.
    pub fn u8(&mut self, what: &str) -> Result<u8, ReadError> {
        Ok(self.take(1, what)?[0])
    }
    /// `u32`.
    pub fn u32(&mut self, what: &str) -> Result<u32, ReadError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    /// `u64`.
    pub fn u64(&mut self, what: &str) -> Result<u64, ReadError> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
    /// `f64`.
    pub fn f64(&mut self, what: &str) -> Result<f64, ReadError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    /// A length, checked against the bytes left (`each` bytes per item).
    pub fn len(&mut self, each: usize, what: &str) -> Result<usize, ReadError> {
        let n = self.u64(what)?;
        let left = (self.bytes.len() - self.at) as u64;
        if n.saturating_mul(each.max(1) as u64) > left {
            return Err(ReadError(format!(
                "length {n} of {what} at byte {} runs past the end ({left} bytes left)",
                self.at
            )));
        }
        Ok(n as usize)
    }
    /// A string.
    pub fn str(&mut self, what: &str) -> Result<String, ReadError> {
        let n = self.len(1, what)?;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec())
            .map_err(|_| ReadError(format!("{what} at byte {} is not UTF-8", self.at)))
    }
    /// `[f64]`.
    pub fn f64s(&mut self, what: &str) -> Result<Vec<f64>, ReadError> {
        let n = self.len(8, what)?;
        (0..n).map(|_| self.f64(what)).collect()
    }
    /// `[u32]`.
    pub fn u32s(&mut self, what: &str) -> Result<Vec<u32>, ReadError> {
        let n = self.len(4, what)?;
        (0..n).map(|_| self.u32(what)).collect()
    }
    /// `[u64]`.
    pub fn u64s(&mut self, what: &str) -> Result<Vec<u64>, ReadError> {
        let n = self.len(8, what)?;
        (0..n).map(|_| self.u64(what)).collect()
    }
    /// `[bool]`.
    pub fn bools(&mut self, what: &str) -> Result<Vec<bool>, ReadError> {
        let n = self.len(1, what)?;
        (0..n).map(|_| Ok(self.u8(what)? != 0)).collect()
    }
    /// A vector.
    pub fn vec3(&mut self, what: &str) -> Result<Vector3<f64>, ReadError> {
        Ok(Vector3::new(
            self.f64(what)?,
            self.f64(what)?,
            self.f64(what)?,
        ))
    }
    /// `[Vector3]`.
    pub fn vec3s(&mut self, what: &str) -> Result<Vec<Vector3<f64>>, ReadError> {
        let n = self.len(24, what)?;
        (0..n).map(|_| self.vec3(what)).collect()
    }
}

/// FNV-1a, 64 bit: the checksum at the end of a checkpoint (it detects a
/// truncated or damaged file; it is not a cryptographic hash).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}
