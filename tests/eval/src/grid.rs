//! The tasks of a sweep: every (set-up, policy, bowl), each bowl's world seed, and the shard a
//! task belongs to.
//!
//! Owns [`Sweep`], [`tasks`], [`Shard`] and [`bowl_seed`]. Invariants: the task list is in one
//! fixed order (set-up, bowl, policy) whatever the options' order; a bowl's seed depends on the
//! sweep seed, the set-up and the bowl number only, so every policy meets the same bowls; the
//! shards `1/M .. M/M` partition the task list.

use crate::bowl::BowlTask;
use crate::setup::Setup;
use lava_vision::policy::PolicyKind;

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Policies.
    pub policies: Vec<PolicyKind>,
    /// Set-ups.
    pub setups: Vec<Setup>,
    /// Bowls per (set-up, policy).
    pub bowls: u32,
    /// The sweep's seed.
    pub seed: u64,
}

/// One shard `K/M` of a sweep (1-based `K`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=of.
    pub index: u32,
    /// Shards in all.
    pub of: u32,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 1, of: 1 };

    /// Parses `K/M`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (k, m) = text
            .split_once('/')
            .ok_or_else(|| format!("shard {text:?}: expected K/M, e.g. 3/8"))?;
        let k: u32 = k
            .trim()
            .parse()
            .map_err(|_| format!("shard {text:?}: K is not a number"))?;
        let m: u32 = m
            .trim()
            .parse()
            .map_err(|_| format!("shard {text:?}: M is not a number"))?;
        if m == 0 || k == 0 || k > m {
            return Err(format!("shard {text:?}: need 1 <= K <= M"));
        }
        Ok(Shard { index: k, of: m })
    }
}

/// SplitMix64: a well-mixed 64-bit hash.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The world seed of bowl `bowl` of set-up `setup` in a sweep seeded `seed`.
pub fn bowl_seed(seed: u64, setup: &Setup, bowl: u32) -> u64 {
    let name = setup.name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    });
    mix(mix(seed) ^ name ^ (u64::from(bowl) << 40))
}

/// The tasks of `sweep` that belong to `shard`, in the sweep's fixed order.
pub fn tasks(sweep: &Sweep, shard: Shard) -> Vec<BowlTask> {
    let mut policies = sweep.policies.clone();
    policies.sort_by_key(|p| PolicyKind::ALL.iter().position(|q| q == p));
    policies.dedup();
    let mut all = Vec::new();
    for setup in &sweep.setups {
        for bowl in 0..sweep.bowls {
            for policy in &policies {
                all.push(BowlTask {
                    policy: *policy,
                    setup: *setup,
                    bowl,
                    seed: bowl_seed(sweep.seed, setup, bowl),
                });
            }
        }
    }
    all.into_iter()
        .enumerate()
        .filter(|(i, _)| (*i as u32) % shard.of == shard.index - 1)
        .map(|(_, t)| t)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep() -> Sweep {
        Sweep {
            policies: vec![PolicyKind::Fts, PolicyKind::Lava],
            setups: crate::setup::all(),
            bowls: 3,
            seed: 9,
        }
    }

    #[test]
    fn shards_partition_the_tasks_and_policies_share_bowls() {
        let all = tasks(&sweep(), Shard::ALL);
        assert_eq!(all.len(), 16 * 3 * 2);
        let mut joined: Vec<_> = (1..=4)
            .flat_map(|k| tasks(&sweep(), Shard { index: k, of: 4 }))
            .map(|t| (t.setup.name, t.bowl, t.policy.name()))
            .collect();
        joined.sort();
        let mut want: Vec<_> = all
            .iter()
            .map(|t| (t.setup.name, t.bowl, t.policy.name()))
            .collect();
        want.sort();
        assert_eq!(joined, want);
        // LAVA comes first whatever the options' order; both policies meet the same bowl.
        assert_eq!(all[0].policy, PolicyKind::Lava);
        assert_eq!(all[0].seed, all[1].seed);
        assert_ne!(all[0].seed, all[2].seed);
        assert_eq!(Shard::parse("3/8"), Ok(Shard { index: 3, of: 8 }));
        assert!(Shard::parse("9/8").is_err() && Shard::parse("x").is_err());
    }
}
