//! The little-endian binary codec of checkpoints: an encoder, a bounds-checked decoder, the
//! FNV-1a checksum, and `Codec` for the types of the per-particle fields (so that the field
//! registry in `particles` encodes every field it declares).

use crate::geometry::{Sym3, V};

/// 64-bit FNV-1a hash.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Little-endian encoder.
#[derive(Default)]
pub struct Enc(pub Vec<u8>);

impl Enc {
    pub fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    pub fn u16(&mut self, x: u16) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
    pub fn f64s(&mut self, v: &[f64]) {
        v.iter().for_each(|&x| self.f64(x));
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
}

/// Little-endian decoder over a byte slice; every read is bounds-checked.
pub struct Dec<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Dec<'a> {
    pub fn new(b: &'a [u8]) -> Self {
        Dec { b, pos: 0 }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.b.len() - self.pos < n {
            return Err(format!(
                "truncated: needs {n} more bytes at offset {}",
                self.pos
            ));
        }
        let s = &self.b[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn arr<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    pub fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.arr()?))
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.arr()?))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.arr()?))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
    pub fn str(&mut self) -> Result<String, String> {
        let n = self.u32()? as usize;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| "a name is not UTF-8".to_string())
    }
    pub fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.u64()?;
        let n = usize::try_from(n).map_err(|_| format!("section length {n} too large"))?;
        self.take(n)
    }
    /// A count of items of `size` bytes, refused when the rest cannot hold them.
    pub fn count(&mut self, size: usize) -> Result<usize, String> {
        let n = self.u64()?;
        let left = (self.b.len() - self.pos) as u64;
        if n.saturating_mul(size as u64) > left {
            return Err(format!("count {n} exceeds the remaining {left} bytes"));
        }
        Ok(n as usize)
    }
    pub fn f64s(&mut self, n: usize) -> Result<Vec<f64>, String> {
        (0..n).map(|_| self.f64()).collect()
    }
    pub fn done(&self) -> Result<(), String> {
        if self.pos == self.b.len() {
            Ok(())
        } else {
            Err(format!(
                "{} unread bytes at the end",
                self.b.len() - self.pos
            ))
        }
    }
}

/// A per-particle value type that the checkpoint can hold.
pub trait Codec: Sized {
    fn put(&self, e: &mut Enc);
    fn get(d: &mut Dec) -> Result<Self, String>;
}

impl Codec for f64 {
    fn put(&self, e: &mut Enc) {
        e.f64(*self)
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        d.f64()
    }
}
impl Codec for u16 {
    fn put(&self, e: &mut Enc) {
        e.u16(*self)
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        d.u16()
    }
}
impl Codec for u32 {
    fn put(&self, e: &mut Enc) {
        e.u32(*self)
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        d.u32()
    }
}
impl Codec for bool {
    fn put(&self, e: &mut Enc) {
        e.u8(*self as u8)
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        d.u8().map(|b| b != 0)
    }
}
impl<const D: usize> Codec for V<D> {
    fn put(&self, e: &mut Enc) {
        self.0.iter().for_each(|&x| e.f64(x));
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        let mut v = [0.0; D];
        for x in &mut v {
            *x = d.f64()?;
        }
        Ok(V(v))
    }
}
impl Codec for Sym3 {
    fn put(&self, e: &mut Enc) {
        self.0.iter().for_each(|&x| e.f64(x));
    }
    fn get(d: &mut Dec) -> Result<Self, String> {
        let mut v = [0.0; 6];
        for x in &mut v {
            *x = d.f64()?;
        }
        Ok(Sym3(v))
    }
}
