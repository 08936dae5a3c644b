//! A run's outputs as one number: FNV-1a over the recorded signals' names and the bits of
//! every sample (time, driver, plant and observer). Two runs have the same digest when
//! every bit of every signal agrees, so a refactoring that means to change nothing, or the
//! same system on another platform, is checked by comparing digests.

use crate::record::Recording;
use crate::runner::Run;

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0100_0000_01b3;

pub fn digest(recording: &Recording) -> u64 {
    let bits = recording
        .time
        .iter()
        .chain(recording.columns.iter().flatten())
        .map(|x| x.to_bits());
    let words = recording
        .names
        .iter()
        .flat_map(|n| n.bytes().map(u64::from))
        .chain(bits);
    words
        .flat_map(u64::to_le_bytes)
        .fold(OFFSET, |h, byte| (h ^ u64::from(byte)).wrapping_mul(PRIME))
}

/// `scenario variant digest`, the line the digest lists hold.
pub fn line(run: &Run) -> String {
    format!(
        "{} {} {:016x}",
        run.scenario.id,
        run.variant.label(),
        digest(&run.recording)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(x: f64) -> Recording {
        Recording {
            time: vec![0.0, 0.001],
            names: vec!["a".into()],
            columns: vec![vec![1.0, x]],
        }
    }

    #[test]
    fn one_bit_of_one_sample_changes_the_digest() {
        let x = 0.3_f64;
        let next = f64::from_bits(x.to_bits() + 1);
        assert_ne!(digest(&recording(x)), digest(&recording(next)));
        assert_eq!(digest(&recording(x)), digest(&recording(x)));
    }

    #[test]
    fn an_empty_recording_hashes_to_the_offset() {
        assert_eq!(digest(&Recording::default()), OFFSET);
    }
}
