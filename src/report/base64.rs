//! Standard base64 (RFC 4648 §4, with `=` padding), encoding only: what a
//! `data:` URI needs to carry a PNG inside an HTML page.
//!
//! # References
//! S. Josefsson, *The Base16, Base32, and Base64 Data Encodings*, RFC 4648
//! (2006), §4 and the test vectors of §10.

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Encodes `bytes` as padded standard base64.
pub fn encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        // Three bytes → 24 bits → four 6-bit digits; a short final chunk
        // yields 2 or 3 digits and is padded to 4 with '='.
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        let digits = chunk.len() + 1;
        for i in 0..4 {
            if i < digits {
                let index = (n >> (18 - 6 * i)) & 0x3f;
                out.push(ALPHABET[index as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Test-only decoder, written independently of the encoder (by lookup of
    /// each digit's position in the alphabet), to check round trips.
    pub(crate) fn decode(text: &str) -> Vec<u8> {
        let mut bits: u32 = 0;
        let mut n_bits = 0;
        let mut out = Vec::new();
        for c in text.bytes().filter(|&c| c != b'=') {
            let v = ALPHABET.iter().position(|&a| a == c).expect("base64 digit") as u32;
            bits = (bits << 6) | v;
            n_bits += 6;
            if n_bits >= 8 {
                n_bits -= 8;
                out.push((bits >> n_bits) as u8);
                bits &= (1 << n_bits) - 1;
            }
        }
        out
    }

    #[test]
    fn rfc4648_vectors() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(encode(plain.as_bytes()), coded, "{plain:?}");
            assert_eq!(decode(coded), plain.as_bytes());
        }
    }

    #[test]
    fn every_byte_value_round_trips() {
        // All 256 values, at every offset within a 3-byte group.
        for shift in 0..3 {
            let bytes: Vec<u8> = (0..=255u8).cycle().skip(shift).take(256 + shift).collect();
            assert_eq!(decode(&encode(&bytes)), bytes);
        }
        // The two characters that differ between alphabets: 0xfb 0xff → "+/".
        assert_eq!(encode(&[0xfb, 0xff]), "+/8=");
    }
}
