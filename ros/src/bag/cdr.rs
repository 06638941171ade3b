//! CDR as bags and DDS carry it: a 4-byte encapsulation header (`00 01`
//! little-endian, `00 00` big-endian, then two option bytes) and the body.

use byteorder::{BigEndian, LittleEndian};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A payload that does not decode.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum CdrError {
    /// The payload, of the field's length in bytes, is shorter than the
    /// 4-byte encapsulation header.
    #[error("{0} bytes: too short for a CDR encapsulation header")]
    Short(usize),
    /// The encapsulation's first two bytes (the fields) are neither plain CDR
    /// little-endian (`00 01`) nor big-endian (`00 00`).
    #[error("encapsulation {0:02x}{1:02x} is not plain CDR")]
    Encapsulation(u8, u8),
    /// The body does not decode as the type asked for; the field is the
    /// decoder's error.
    #[error("does not decode as the topic's type: {0}")]
    Body(String),
    /// A message cannot be encoded; the field is the encoder's error.
    #[error("cannot encode: {0}")]
    Encode(String),
}

/// Decodes a message.
pub fn decode<T: DeserializeOwned>(data: &[u8]) -> Result<T, CdrError> {
    if data.len() < 4 {
        return Err(CdrError::Short(data.len()));
    }
    let body = &data[4..];
    let got = match (data[0], data[1]) {
        (0, 1) => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        (0, 0) => cdr_encoding::from_bytes::<T, BigEndian>(body),
        (a, b) => return Err(CdrError::Encapsulation(a, b)),
    };
    got.map(|(v, _)| v).map_err(|e| CdrError::Body(e.to_string()))
}

/// Encodes a message, little-endian.
pub fn encode<T: Serialize>(msg: &T) -> Result<Vec<u8>, CdrError> {
    let mut out = vec![0, 1, 0, 0];
    out.extend(cdr_encoding::to_vec::<T, LittleEndian>(msg).map_err(|e| CdrError::Encode(e.to_string()))?);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::msgs::{Header, Point, PoseStamped, Time};

    #[test]
    fn round_trips_and_refuses_garbage() {
        let p = PoseStamped {
            header: Header {
                stamp: Time { sec: 3, nanosec: 4 },
                frame_id: "world".into(),
            },
            pose: crate::node::msgs::Pose {
                position: Point { x: 1.0, y: 2.0, z: 3.0 },
                ..Default::default()
            },
        };
        let bytes = encode(&p).unwrap();
        assert_eq!(&bytes[..4], &[0, 1, 0, 0]);
        assert_eq!(decode::<PoseStamped>(&bytes), Ok(p));
        assert_eq!(decode::<PoseStamped>(&[0, 1]), Err(CdrError::Short(2)));
        assert!(matches!(
            decode::<PoseStamped>(&[0, 1, 0, 0, 9, 9]),
            Err(CdrError::Body(_))
        ));
        assert_eq!(
            decode::<PoseStamped>(&[0, 7, 0, 0, 9]),
            Err(CdrError::Encapsulation(0, 7))
        );
    }
}
