//! The optional image layout of a species, `<id>/frames/`: for data that start from images
//! (the paper's contours came from micrographs, Methods "Image analysis of buckling events").
//!
//! - `<id>/frames/index.csv`, columns `event,frame,time_s,pixel_size_um,stack,stack_sha256`:
//!   one row per frame, frames of an event in time order; `time_s` as in contours.csv
//!   (relative to the head's first contact as well as the tracker knows it; frames before it
//!   are negative); `stack` the event's image file in this folder.
//! - `<id>/frames/<stack>`: one compressed stack per event, a greyscale PNG (8 or 16 bit) of
//!   the event's frames one below the other, in the index's order, all of the same height.
//!
//! A step declares only `index.csv`; the index carries each stack's sha256, which is checked
//! on reading, so the cache key (the index's hash) follows the stacks' content.

use std::path::Path;

use super::error::DatasetError;
use super::hash::sha256_hex;

/// The index file's name inside `<id>/frames/`.
pub const FRAMES_INDEX: &str = "index.csv";
const HEADER: &str = "event,frame,time_s,pixel_size_um,stack,stack_sha256";

/// One row of `index.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameEntry {
    pub event: String,
    pub frame: u32,
    pub time_s: f64,
    pub pixel_size_um: f64,
    pub stack: String,
    pub stack_sha256: String,
}

/// Parses `index.csv` text; errors name the file, line and column.
pub fn parse_index(path: &Path, text: &str) -> Result<Vec<FrameEntry>, DatasetError> {
    let at = |line: usize, column: &str, why: String| {
        DatasetError::spec(
            format!("{}:{line}", path.display()),
            format!("column '{column}': {why}"),
        )
    };
    let mut lines = text.trim_start_matches('\u{feff}').lines();
    match lines.next() {
        Some(h) if h.trim_end() == HEADER => {}
        other => {
            return Err(DatasetError::spec(
                format!("{}:1", path.display()),
                format!("header must be `{HEADER}`, got {:?}", other.unwrap_or("")),
            ));
        }
    }
    let mut out: Vec<FrameEntry> = Vec::new();
    for (k, line) in lines.enumerate() {
        let n = k + 2;
        let f: Vec<&str> = line.trim_end().split(',').collect();
        if f.len() != 6 {
            return Err(DatasetError::spec(
                format!("{}:{n}", path.display()),
                format!("expected 6 fields, found {}", f.len()),
            ));
        }
        let frame: u32 = f[1].parse().map_err(|_| {
            at(
                n,
                "frame",
                format!("expected a non-negative integer, got {:?}", f[1]),
            )
        })?;
        let time_s: f64 = f[2]
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| {
                at(
                    n,
                    "time_s",
                    format!("expected a finite number, got {:?}", f[2]),
                )
            })?;
        let pixel_size_um: f64 = f[3]
            .parse()
            .ok()
            .filter(|p: &f64| p.is_finite() && *p > 0.0)
            .ok_or_else(|| {
                at(
                    n,
                    "pixel_size_um",
                    format!("expected a positive number, got {:?}", f[3]),
                )
            })?;
        if f[4].is_empty() || f[4].contains('/') || f[4].contains("..") {
            return Err(at(
                n,
                "stack",
                format!("expected a file name in frames/, got {:?}", f[4]),
            ));
        }
        let sha = f[5].strip_prefix("sha256:").unwrap_or(f[5]);
        if sha.len() != 64 || !sha.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(at(
                n,
                "stack_sha256",
                format!("expected 64 hex digits, got {:?}", f[5]),
            ));
        }
        if let Some(prev) = out.last()
            && prev.event == f[0]
            && (frame <= prev.frame || time_s <= prev.time_s)
        {
            return Err(at(
                n,
                "frame",
                format!("frames of event {:?} must increase in time", f[0]),
            ));
        }
        out.push(FrameEntry {
            event: f[0].to_string(),
            frame,
            time_s,
            pixel_size_um,
            stack: f[4].to_string(),
            stack_sha256: sha.to_ascii_lowercase(),
        });
    }
    Ok(out)
}

/// A decoded stack: `n` frames of `width × height` 8-bit pixels (16-bit stacks are scaled
/// to 8 bits by their maximum, which keeps the darkness ratios the midline step uses).
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    pub width: u32,
    pub height: u32,
    pub frames: Vec<Vec<u8>>,
}

/// Reads a stack of `n` frames, checking its sha256 against the index.
pub fn read_stack(path: &Path, sha256: &str, n: usize) -> Result<Stack, DatasetError> {
    let bytes = std::fs::read(path).map_err(|e| DatasetError::io(path, e))?;
    if sha256_hex(&bytes) != sha256 {
        return Err(DatasetError::spec(
            path,
            "checksum mismatch against frames/index.csv",
        ));
    }
    decode_stack(&bytes, n).map_err(|m| DatasetError::spec(path, m))
}

/// Decodes a PNG stack of `n` frames (see [`Stack`]).
pub fn decode_stack(bytes: &[u8], n: usize) -> Result<Stack, String> {
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| format!("not a PNG stack: {e}"))?;
    let (w, h) = (img.width(), img.height());
    if n == 0 || h % n as u32 != 0 {
        return Err(format!(
            "stack height {h} px is not a multiple of its {n} frames"
        ));
    }
    let luma: Vec<u8> = match img {
        image::DynamicImage::ImageLuma16(b) => {
            let max = b.pixels().map(|p| p[0]).max().unwrap_or(1).max(1);
            b.pixels()
                .map(|p| (u32::from(p[0]) * 255 / u32::from(max)) as u8)
                .collect()
        }
        other => other.to_luma8().into_raw(),
    };
    let fh = h / n as u32;
    let per = (w * fh) as usize;
    Ok(Stack {
        width: w,
        height: fh,
        frames: luma.chunks_exact(per).map(<[u8]>::to_vec).collect(),
    })
}

/// Encodes frames of equal size as one 8-bit PNG stack.
pub fn encode_stack(width: u32, height: u32, frames: &[Vec<u8>]) -> Result<Vec<u8>, String> {
    let mut all = Vec::with_capacity(frames.iter().map(Vec::len).sum());
    for f in frames {
        if f.len() != (width * height) as usize {
            return Err(format!(
                "a frame holds {} pixels, not {width}×{height}",
                f.len()
            ));
        }
        all.extend_from_slice(f);
    }
    let mut out = Vec::new();
    let enc = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        enc,
        &all,
        width,
        height * frames.len() as u32,
        image::ExtendedColorType::L8,
    )
    .map_err(|e| e.to_string())?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stacks_round_trip_and_index_errors_name_line_and_column() {
        let frames = vec![vec![10u8; 12], vec![200u8; 12]];
        let png = encode_stack(4, 3, &frames).unwrap();
        let back = decode_stack(&png, 2).unwrap();
        assert_eq!((back.width, back.height), (4, 3));
        assert_eq!(back.frames, frames);
        assert!(decode_stack(&png, 4).is_err());

        let sha = sha256_hex(&png);
        let good =
            format!("{HEADER}\ne1,0,-1.0,0.75,e1.png,sha256:{sha}\ne1,1,0.0,0.75,e1.png,{sha}\n");
        let idx = parse_index(Path::new("x/frames/index.csv"), &good).unwrap();
        assert_eq!(idx.len(), 2);
        assert_eq!(idx[1].stack_sha256, sha);
        let bad = good.replace("e1,1,0.0,0.75", "e1,1,0.0,-2");
        let e = parse_index(Path::new("x/frames/index.csv"), &bad)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("index.csv:3") && e.contains("pixel_size_um"),
            "{e}"
        );
        let back_in_time = good.replace("e1,1,0.0", "e1,1,-2.0");
        assert!(parse_index(Path::new("i.csv"), &back_in_time).is_err());
    }
}
