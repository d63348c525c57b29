//! The serialized FMU state: a versioned, checked envelope around the bincode of a snapshot.
//!
//! Layout (little endian): magic `b"PGFMUST\0"` (8 bytes), format version (u32), length of the
//! GUID (u32) and the GUID's bytes, payload length (u64), payload (bincode), FNV-1a 64 checksum
//! of everything before it (u64). A state from another FMU, another format version, a truncated
//! buffer or a flipped bit is rejected with a message saying which.

const MAGIC: &[u8; 8] = b"PGFMUST\0";
/// Bumped whenever the snapshot's layout changes.
/// 2: the outputs gained the carriers' step-mean accelerations.
/// 3: the model state gained the anti-alias filter's history, the outputs the filtered
/// accelerations and the filter's delay.
/// 4: the filter's history gained the stage-2 housing sensor's channel, the outputs a housing
/// signal per stage.
/// 5: the filter's history holds the rings of a multistage decimator (per stage, channels
/// interleaved in groups) and each stage's position and phase.
pub const FORMAT_VERSION: u32 = 5;

/// FNV-1a, 64 bit: a checksum against corruption, not a cryptographic hash.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Wraps a payload for the FMU with this GUID.
pub fn wrap(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 40);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Why bytes are not a serialized state of this FMU.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StateBytesError {
    #[error("serialized FMU state is truncated (in the {part})")]
    Truncated { part: &'static str },
    #[error("these bytes are not a serialized PlanetaryGearbox-family FMU state")]
    NotAState,
    #[error(
        "serialized FMU state has format version {found}, this FMU reads version {FORMAT_VERSION}"
    )]
    Version { found: u32 },
    #[error("serialized FMU state belongs to the FMU with GUID {theirs}, this one is {ours}")]
    OtherFmu { theirs: String, ours: String },
    #[error(
        "serialized FMU state: payload length {length} is larger than this machine can address"
    )]
    PayloadTooLarge { length: u64 },
    #[error("serialized FMU state has {extra} bytes after its checksum")]
    TrailingBytes { extra: usize },
    #[error("serialized FMU state: checksum mismatch (the bytes were altered)")]
    Checksum,
}

fn take<'a>(
    bytes: &mut &'a [u8],
    n: usize,
    part: &'static str,
) -> Result<&'a [u8], StateBytesError> {
    if bytes.len() < n {
        return Err(StateBytesError::Truncated { part });
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

/// The next `N` bytes as an array (`take` has checked the length).
fn take_array<const N: usize>(
    bytes: &mut &[u8],
    part: &'static str,
) -> Result<[u8; N], StateBytesError> {
    Ok(take(bytes, N, part)?
        .try_into()
        .expect("take returns N bytes"))
}

/// Checks the envelope and returns the payload.
pub fn unwrap<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], StateBytesError> {
    let mut rest = bytes;
    if take(&mut rest, 8, "magic")? != MAGIC {
        return Err(StateBytesError::NotAState);
    }
    let found = u32::from_le_bytes(take_array(&mut rest, "version")?);
    if found != FORMAT_VERSION {
        return Err(StateBytesError::Version { found });
    }
    let guid_len = u32::from_le_bytes(take_array(&mut rest, "GUID length")?);
    let their_guid = take(&mut rest, guid_len as usize, "GUID")?;
    if their_guid != guid.as_bytes() {
        return Err(StateBytesError::OtherFmu {
            theirs: String::from_utf8_lossy(their_guid).into_owned(),
            ours: guid.to_owned(),
        });
    }
    let length = u64::from_le_bytes(take_array(&mut rest, "payload length")?);
    let len = usize::try_from(length).map_err(|_| StateBytesError::PayloadTooLarge { length })?;
    let payload = take(&mut rest, len, "payload")?;
    let sum = u64::from_le_bytes(take_array(&mut rest, "checksum")?);
    if !rest.is_empty() {
        return Err(StateBytesError::TrailingBytes { extra: rest.len() });
    }
    let covered = bytes.len() - 8;
    if fnv1a(&bytes[..covered]) != sum {
        return Err(StateBytesError::Checksum);
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_every_corruption_is_caught() {
        let bytes = wrap("{g}", b"payload");
        assert_eq!(unwrap("{g}", &bytes).unwrap(), b"payload");
        assert!(matches!(
            unwrap("{other}", &bytes),
            Err(StateBytesError::OtherFmu { theirs, .. }) if theirs == "{g}"
        ));
        assert_eq!(
            unwrap("{g}", &bytes[..bytes.len() - 1]),
            Err(StateBytesError::Truncated { part: "checksum" })
        );
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert!(unwrap("{g}", &bad).is_err(), "flipped byte {i} accepted");
        }
        let mut long = bytes.clone();
        long.push(0);
        assert_eq!(
            unwrap("{g}", &long),
            Err(StateBytesError::TrailingBytes { extra: 1 })
        );
    }

    /// A state of the previous format (4: the single-stage filter's rings), checksum and all
    /// valid, is refused by its version, with both versions in the message.
    #[test]
    fn a_state_of_the_previous_format_is_refused_by_its_version() {
        let mut old = wrap("{g}", b"payload");
        old[8..12].copy_from_slice(&4u32.to_le_bytes());
        let covered = old.len() - 8;
        let sum = fnv1a(&old[..covered]);
        old[covered..].copy_from_slice(&sum.to_le_bytes());
        let err = unwrap("{g}", &old).unwrap_err();
        assert_eq!(err, StateBytesError::Version { found: 4 });
        assert_eq!(
            err.to_string(),
            "serialized FMU state has format version 4, this FMU reads version 5"
        );
    }
}
