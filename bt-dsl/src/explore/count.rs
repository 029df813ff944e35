//! Exact counts of paths and guard literals, which outgrow every machine integer: the
//! paper's tree widened to 200 pairs has about 2^200 paths per state.

use std::fmt;
use std::ops::{Add, Mul};

/// A non-negative integer of any size.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Count {
    /// Base 2^32 digits, least significant first, without trailing zeros.
    limbs: Vec<u32>,
}

impl Count {
    /// Zero.
    pub fn zero() -> Count {
        Count { limbs: Vec::new() }
    }

    /// One.
    pub fn one() -> Count {
        Count::from(1)
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.limbs.is_empty()
    }

    /// The value, when it fits in a `u128`.
    pub fn to_u128(&self) -> Option<u128> {
        if self.limbs.len() > 4 {
            return None;
        }
        Some(
            self.limbs
                .iter()
                .rev()
                .fold(0u128, |acc, &limb| (acc << 32) | u128::from(limb)),
        )
    }

    fn trim(mut self) -> Count {
        while self.limbs.last() == Some(&0) {
            self.limbs.pop();
        }
        self
    }

    /// Divides by `divisor` in place and returns the remainder.
    fn div_small(&mut self, divisor: u32) -> u32 {
        let mut rest = 0u64;
        for limb in self.limbs.iter_mut().rev() {
            let value = (rest << 32) | u64::from(*limb);
            *limb = (value / u64::from(divisor)) as u32;
            rest = value % u64::from(divisor);
        }
        let trimmed = std::mem::take(self).trim();
        *self = trimmed;
        rest as u32
    }
}

impl From<u64> for Count {
    fn from(value: u64) -> Count {
        Count {
            limbs: vec![value as u32, (value >> 32) as u32],
        }
        .trim()
    }
}

impl Add<&Count> for &Count {
    type Output = Count;

    fn add(self, other: &Count) -> Count {
        let len = self.limbs.len().max(other.limbs.len());
        let mut limbs = Vec::with_capacity(len + 1);
        let mut carry = 0u64;
        for i in 0..len {
            let sum = u64::from(self.limbs.get(i).copied().unwrap_or(0))
                + u64::from(other.limbs.get(i).copied().unwrap_or(0))
                + carry;
            limbs.push(sum as u32);
            carry = sum >> 32;
        }
        limbs.push(carry as u32);
        Count { limbs }.trim()
    }
}

impl Mul<&Count> for &Count {
    type Output = Count;

    fn mul(self, other: &Count) -> Count {
        if self.is_zero() || other.is_zero() {
            return Count::zero();
        }
        let mut limbs = vec![0u32; self.limbs.len() + other.limbs.len()];
        for (i, &a) in self.limbs.iter().enumerate() {
            let mut carry = 0u64;
            for (j, &b) in other.limbs.iter().enumerate() {
                let value = u64::from(a) * u64::from(b) + u64::from(limbs[i + j]) + carry;
                limbs[i + j] = value as u32;
                carry = value >> 32;
            }
            limbs[i + other.limbs.len()] = carry as u32;
        }
        Count { limbs }.trim()
    }
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return f.write_str("0");
        }
        // Nine decimal digits at a time, most significant group last.
        let mut rest = self.clone();
        let mut groups = Vec::new();
        while !rest.is_zero() {
            groups.push(rest.div_small(1_000_000_000));
        }
        let mut text = groups.pop().map(|g| g.to_string()).unwrap_or_default();
        for group in groups.iter().rev() {
            text.push_str(&format!("{group:09}"));
        }
        f.pad(&text)
    }
}

#[cfg(test)]
mod tests {
    use super::Count;

    #[test]
    fn sums_and_products_agree_with_u128() {
        let values = [
            0u64,
            1,
            2,
            3,
            1 << 31,
            u32::MAX as u64,
            u64::MAX,
            12_345_678_901,
        ];
        for &a in &values {
            for &b in &values {
                let (ca, cb) = (Count::from(a), Count::from(b));
                assert_eq!((&ca + &cb).to_u128(), Some(a as u128 + b as u128));
                assert_eq!((&ca * &cb).to_u128(), Some(a as u128 * b as u128));
                assert_eq!((&ca * &cb).to_string(), (a as u128 * b as u128).to_string());
            }
        }
    }

    #[test]
    fn prints_numbers_beyond_u128() {
        let mut value = Count::one();
        let two = Count::from(2);
        for _ in 0..200 {
            value = &value * &two;
        }
        assert_eq!(value.to_u128(), None);
        assert_eq!(
            value.to_string(),
            "1606938044258990275541962092341162602522202993782792835301376"
        );
    }
}
