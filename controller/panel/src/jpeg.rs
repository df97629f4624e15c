//! Preview frames: a 640 x 480 RGB camera image, halved and JPEG-encoded with OpenCV, small
//! enough to send to a browser a few times a second.

use lava_msg::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use opencv::core::{Mat, Size, Vector};
use opencv::prelude::*;
use opencv::{imgcodecs, imgproc};

/// JPEG quality of the preview (0-100).
const QUALITY: i32 = 75;

/// Why a preview could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PreviewEncodeError {
    /// The image is not 640 x 480 RGB.
    #[error("a preview needs {FRAME_BYTES} bytes of RGB, got {0}")]
    Size(usize),
    /// OpenCV failed.
    #[error("opencv: {0}")]
    OpenCv(#[from] opencv::Error),
}

/// The image at half size as JPEG bytes.
pub fn encode_preview(rgb: &[u8]) -> Result<Vec<u8>, PreviewEncodeError> {
    if rgb.len() != FRAME_BYTES {
        return Err(PreviewEncodeError::Size(rgb.len()));
    }
    let flat = Mat::new_rows_cols_with_data(FRAME_HEIGHT as i32, (FRAME_WIDTH * 3) as i32, rgb)?;
    let shaped = flat.reshape(3, FRAME_HEIGHT as i32)?;
    let mut bgr = Mat::default();
    imgproc::cvt_color_def(&shaped, &mut bgr, imgproc::COLOR_RGB2BGR)?;
    let mut small = Mat::default();
    let size = Size::new(FRAME_WIDTH as i32 / 2, FRAME_HEIGHT as i32 / 2);
    imgproc::resize(&bgr, &mut small, size, 0.0, 0.0, imgproc::INTER_AREA)?;
    let mut out = Vector::<u8>::new();
    let params = Vector::from_slice(&[imgcodecs::IMWRITE_JPEG_QUALITY, QUALITY]);
    imgcodecs::imencode(".jpg", &small, &mut out, &params)?;
    Ok(out.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_becomes_a_jpeg_and_a_wrong_size_is_refused() {
        let rgb = vec![128u8; FRAME_BYTES];
        let jpeg = encode_preview(&rgb).unwrap();
        assert_eq!(&jpeg[..3], &[0xFF, 0xD8, 0xFF], "JPEG magic");
        assert!(jpeg.len() < 20_000, "{} bytes", jpeg.len());
        assert!(matches!(
            encode_preview(&rgb[..100]),
            Err(PreviewEncodeError::Size(100))
        ));
    }
}
