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
pub const FORMAT_VERSION: u32 = 3;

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

fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("serialized FMU state is truncated (in the {what})"));
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

/// Checks the envelope and returns the payload.
pub fn unwrap<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], String> {
    let mut rest = bytes;
    if take(&mut rest, 8, "magic")? != MAGIC {
        return Err("these bytes are not a serialized PlanetaryGearbox-family FMU state".into());
    }
    let version = u32::from_le_bytes(take(&mut rest, 4, "version")?.try_into().expect("4 bytes"));
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u32::from_le_bytes(
        take(&mut rest, 4, "GUID length")?
            .try_into()
            .expect("4 bytes"),
    );
    let their_guid = take(&mut rest, guid_len as usize, "GUID")?;
    if their_guid != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to the FMU with GUID {}, this one is {guid}",
            String::from_utf8_lossy(their_guid)
        ));
    }
    let len = u64::from_le_bytes(
        take(&mut rest, 8, "payload length")?
            .try_into()
            .expect("8 bytes"),
    );
    let len = usize::try_from(len).map_err(|_| "serialized FMU state: payload length too large")?;
    let payload = take(&mut rest, len, "payload")?;
    let sum = u64::from_le_bytes(take(&mut rest, 8, "checksum")?.try_into().expect("8 bytes"));
    if !rest.is_empty() {
        return Err(format!(
            "serialized FMU state has {} bytes after its checksum",
            rest.len()
        ));
    }
    let covered = bytes.len() - 8;
    if fnv1a(&bytes[..covered]) != sum {
        return Err("serialized FMU state: checksum mismatch (the bytes were altered)".into());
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
        assert!(unwrap("{other}", &bytes).unwrap_err().contains("GUID"));
        assert!(unwrap("{g}", &bytes[..bytes.len() - 1])
            .unwrap_err()
            .contains("truncated"));
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert!(unwrap("{g}", &bad).is_err(), "flipped byte {i} accepted");
        }
        let mut long = bytes.clone();
        long.push(0);
        assert!(unwrap("{g}", &long).is_err());
    }
}
