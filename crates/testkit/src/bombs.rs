//! Decompression bombs for the crafted-input tests: small files that unpack to far more than
//! any reader may take, built without ever holding what they unpack to.

use std::io::Write;

/// `times` gzip members, each `member` compressed: what a gzip reader that reads on through
/// concatenated members (as `gzip -d` does) unpacks to `times × member.len()` bytes, from a
/// file `times` times one member's compressed size.
///
/// # Panics
/// Never, but for a failed in-memory write.
pub fn gzip_repeated(member: &[u8], times: usize) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    e.write_all(member).expect("in memory");
    let one = e.finish().expect("in memory");
    one.repeat(times)
}

/// A zip archive of one entry `name` holding `content` deflated, its sizes and checksum
/// honest: built by hand (local header, data, central directory, end record).
///
/// # Panics
/// When `content` or its compressed form exceeds 4 GiB (no zip64 here).
pub fn zip_deflated(name: &str, content: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(content).expect("in memory");
    let data = e.finish().expect("in memory");
    let mut crc = flate2::Crc::new();
    crc.update(content);
    let size = u32::try_from(content.len()).expect("under 4 GiB");
    zip_entry(name, 8, crc.sum(), &data, size)
}

/// A zip archive whose one entry claims to unpack to `claimed` bytes (a zip bomb's header)
/// over 4 bytes of stored data.
pub fn zip_claiming(claimed: u32) -> Vec<u8> {
    zip_entry("3D/3dmodel.model", 0, 0, b"<a/>", claimed)
}

/// One entry `name` compressed by `method` (0 stored, 8 deflate) into `data`, declaring
/// `crc` and `size` unpacked bytes.
fn zip_entry(name: &str, method: u16, crc: u32, data: &[u8], size: u32) -> Vec<u8> {
    let name = name.as_bytes();
    let packed = u32::try_from(data.len()).expect("under 4 GiB");
    let le16 = |v: u16| v.to_le_bytes();
    let le32 = |v: u32| v.to_le_bytes();
    // What the local header and the central directory both say: method, time, date, crc, sizes,
    // name length.
    let common = |z: &mut Vec<u8>| {
        z.extend(le16(method));
        z.extend([0; 4]);
        z.extend(le32(crc));
        z.extend(le32(packed));
        z.extend(le32(size));
        z.extend(le16(name.len() as u16));
    };
    let mut z = Vec::new();
    // Local file header: signature, version needed, flags, the common fields, extra length.
    z.extend(le32(0x0403_4b50));
    z.extend(le16(20));
    z.extend(le16(0));
    common(&mut z);
    z.extend(le16(0));
    z.extend(name);
    z.extend(data);
    // Central directory: signature, versions made by and needed, flags, the common fields, then
    // extra, comment, disk, internal and external attributes, and the local header's offset.
    let central = z.len() as u32;
    z.extend(le32(0x0201_4b50));
    z.extend(le16(20));
    z.extend(le16(20));
    z.extend(le16(0));
    common(&mut z);
    z.extend([0; 12]);
    z.extend(le32(0));
    z.extend(name);
    let directory = z.len() as u32 - central;
    z.extend(le32(0x0605_4b50));
    z.extend([0; 4]);
    z.extend(le16(1));
    z.extend(le16(1));
    z.extend(le32(directory));
    z.extend(le32(central));
    z.extend(le16(0));
    z
}
