//! The bytes of the messages between ranks: little-endian `u64` and `f64`
//! (by their bits, so that a value crosses unchanged), written and read
//! in the same order.

use nalgebra::Vector3;

/// Appends values to a message.
#[derive(Debug, Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    /// A `u64`.
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    /// An `f64`, by its bits.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// A vector, x, y, z.
    pub fn v3(&mut self, v: &Vector3<f64>) {
        for k in 0..3 {
            self.f64(v[k]);
        }
    }
}

/// Reads values back from a message, in the order they were written.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader at the message's start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }

    /// Whether every byte has been read.
    pub fn done(&self) -> bool {
        self.at >= self.bytes.len()
    }

    /// The next `u64`. A message shorter than its writer wrote is a bug of
    /// this crate (both sides run the same code), so it panics.
    pub fn u64(&mut self) -> u64 {
        let b: [u8; 8] = self.bytes[self.at..self.at + 8]
            .try_into()
            .expect("a message holds whole 8-byte words");
        self.at += 8;
        u64::from_le_bytes(b)
    }

    /// The next `f64`.
    pub fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }

    /// The next vector.
    pub fn v3(&mut self) -> Vector3<f64> {
        let x = self.f64();
        let y = self.f64();
        let z = self.f64();
        Vector3::new(x, y, z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_cross_bit_for_bit() {
        let mut w = Writer::default();
        let vals = [0.1, -0.0, f64::MIN_POSITIVE / 3.0, f64::NAN, 1e300];
        for v in vals {
            w.f64(v);
        }
        w.u64(u64::MAX);
        w.v3(&Vector3::new(1.0, 2.0, 3.0));
        let mut r = Reader::new(&w.0);
        for v in vals {
            assert_eq!(r.f64().to_bits(), v.to_bits());
        }
        assert_eq!(r.u64(), u64::MAX);
        assert_eq!(r.v3(), Vector3::new(1.0, 2.0, 3.0));
        assert!(r.done());
    }
}
