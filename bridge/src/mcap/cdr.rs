//! CDR encoding as ROS 2 puts it on the wire and rosbag2 in its files: the
//! 4-byte encapsulation header `00 01 00 00` (CDR, little-endian), then the
//! body from the `cdr-encoding` crate that ros2-client uses.
//!
//! `cdr-encoding` aligns each primitive to its size counted from the first
//! byte it writes, so the body is encoded on its own and the header
//! prepended: alignment is relative to the end of the header, as the CDR
//! encapsulation rules (and rmw's Fast CDR) require.

use byteorder::LittleEndian;

use super::RosMessage;
use crate::BridgeError;

/// The encapsulation header: representation identifier CDR_LE (`00 01`) and
/// two zero option bytes.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Encodes `message` as header + CDR body into a new buffer.
pub fn encode_cdr<T: RosMessage>(message: &T) -> Result<Vec<u8>, BridgeError> {
    let mut out = Vec::new();
    encode_cdr_into(message, &mut out)?;
    Ok(out)
}

/// Encodes `message` as header + CDR body into `out`, which is cleared
/// first; reusing one buffer keeps recording free of allocations.
pub fn encode_cdr_into<T: RosMessage>(message: &T, out: &mut Vec<u8>) -> Result<(), BridgeError> {
    out.clear();
    out.extend_from_slice(&CDR_LE_HEADER);
    // A fresh serializer counts from zero, so alignment starts after the
    // header even though the buffer already holds it.
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut *out, message).map_err(|e| {
        BridgeError::Cdr {
            action: "encoding",
            type_name: T::DEFINITION.name,
            reason: e.to_string(),
        }
    })
}

/// Decodes header + CDR body. Refuses any header but little-endian CDR,
/// and bytes left over after the message past the 3 padding bytes CDR may
/// add at the end.
pub fn decode_cdr<T: RosMessage>(data: &[u8]) -> Result<T, BridgeError> {
    let type_name = T::DEFINITION.name;
    if data.len() < 4 || data[..4] != CDR_LE_HEADER {
        return Err(BridgeError::Encapsulation {
            type_name,
            found: data[..data.len().min(4)].to_vec(),
        });
    }
    let body = &data[4..];
    let (message, consumed) =
        cdr_encoding::from_bytes::<T, LittleEndian>(body).map_err(|e| BridgeError::Cdr {
            action: "decoding",
            type_name,
            reason: format!("{e} (body of {} bytes)", body.len()),
        })?;
    if body.len() - consumed > 3 {
        return Err(BridgeError::Cdr {
            action: "decoding",
            type_name,
            reason: format!(
                "{} bytes left after the message (body of {} bytes)",
                body.len() - consumed,
                body.len()
            ),
        });
    }
    Ok(message)
}
