//! Shards of a study (`study --shard K/N`): which grid points a runner owns.

/// Why a shard specification is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    #[error("shard {index}/{count}: the shard count N must be at least 1")]
    NoShards { index: usize, count: usize },
    #[error(
        "shard {index}/{count}: the shard index K must be in 0..={last} (K < N)",
        last = .count.saturating_sub(1)
    )]
    IndexOutOfRange { index: usize, count: usize },
    #[error("shard `{text}`: expected K/N with whole numbers 0 <= K < N (e.g. 0/4 .. 3/4)")]
    Syntax { text: String },
}

/// Shard `index` of `count` of a study: the points whose grid index k has
/// `k % count == index`, so every shard has work at every level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; errors name the value and what is allowed.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 {
            return Err(ShardError::NoShards { index, count });
        }
        if index >= count {
            return Err(ShardError::IndexOutOfRange { index, count });
        }
        Ok(Shard { index, count })
    }

    /// Parses `K/N` (e.g. `3/4`).
    pub fn parse(s: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError::Syntax {
            text: s.to_string(),
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }

    /// Whether grid point `k` belongs to this shard.
    pub fn owns(&self, k: usize) -> bool {
        k % self.count == self.index
    }

    /// The shard's tag, `K-of-N`, from which `study::store` names its record file.
    pub fn file_tag(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Shard errors name the value given and what is allowed.
    #[test]
    fn shard_specifications() {
        assert_eq!(Shard::parse(" 3 / 4"), Ok(Shard { index: 3, count: 4 }));
        let msg = |s: &str| Shard::parse(s).err().map(|e| e.to_string());
        assert_eq!(
            msg("4/4").as_deref(),
            Some("shard 4/4: the shard index K must be in 0..=3 (K < N)")
        );
        assert_eq!(
            msg("0/0").as_deref(),
            Some("shard 0/0: the shard count N must be at least 1")
        );
        assert_eq!(
            msg("x/4").as_deref(),
            Some("shard `x/4`: expected K/N with whole numbers 0 <= K < N (e.g. 0/4 .. 3/4)")
        );
        assert!(matches!(Shard::parse("3"), Err(ShardError::Syntax { .. })));
    }
}
