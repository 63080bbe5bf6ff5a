//! How long MuJoCo's offscreen renderer takes per frame, headless, for the paper's two-link arm
//! and the UR5e moving along a smooth path (RENDER-NOTES.md quotes it).
//!
//! ```text
//! cargo run --release --example render_speed -- [WIDTH HEIGHT [FRAMES [OUT_DIR]]]
//! ```
//!
//! Defaults: 640 × 480, 150 frames per arm. Each arm is timed at the model's quality, without
//! its shadows, and at [`Quality::FAST`]: the whole frame (qpos, `mj_forward`, `mjv_updateScene`, `mjr_render`,
//! `mjr_readPixels`, the row flip) and the renderer's set-up. With OUT_DIR, the first and the
//! middle frame of each are written there as PNG (after the timing).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use mj_ilc::mujoco::{Data, Frame, Framing, Model, Quality, Renderer};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize, default: u32| -> Result<u32, Box<dyn std::error::Error>> {
        Ok(args
            .get(i)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(default))
    };
    let (width, height, frames) = (number(0, 640)?, number(1, 480)?, number(2, 150)?);
    let out = args.get(3).map(PathBuf::from);

    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let arms: [(&str, &str, Framing); 2] = [
        ("two_link", "two_link.xml", Framing::default()),
        (
            "ur5e",
            "arms/ur5e.xml",
            Framing {
                azimuth_deg: 135.0,
                elevation_deg: -25.0,
                margin: 1.1,
            },
        ),
    ];
    for (name, file, framing) in arms {
        let model = Arc::new(Model::from_xml_file(&root.join(file))?);
        let nq = model.nq();
        // A smooth path: each joint swings by up to 1 rad, at its own frequency.
        let path: Vec<Vec<f64>> = (0..frames)
            .map(|k| {
                let s = f64::from(k) / f64::from(frames.max(2) - 1);
                (0..nq)
                    .map(|j| {
                        (1.0 - 0.1 * j as f64)
                            * (std::f64::consts::TAU * s * (1.0 + 0.3 * j as f64)).sin()
                    })
                    .collect()
            })
            .collect();
        let camera = framing.camera(&model, &path, width, height)?;

        let model_quality = Quality::of_model(&model);
        for (label, quality) in [
            ("model's quality", model_quality),
            (
                "no shadows",
                Quality {
                    shadow_size: 0,
                    ..model_quality
                },
            ),
            ("fast", Quality::FAST),
        ] {
            let t = Instant::now();
            let mut renderer = Renderer::with_quality(Arc::clone(&model), width, height, quality)?;
            let setup = t.elapsed();

            let mut data = Data::try_new(Arc::clone(&model)).unwrap();
            let mut frame = Frame::new(width, height);
            let mut keep = Vec::new();
            let t = Instant::now();
            for (k, q) in path.iter().enumerate() {
                data.qpos_mut().copy_from_slice(q);
                data.forward().expect("mj_forward");
                renderer.render_into(&mut data, &camera, &mut frame)?;
                if k == 0 || k == path.len() / 2 {
                    keep.push((k, frame.clone()));
                }
            }
            let per_frame = t.elapsed().as_secs_f64() * 1e3 / f64::from(frames);
            println!(
                "{name}, {label} ({} samples, shadow map {}): {width}×{height}, {frames} frames: \
                 {per_frame:.1} ms per frame, set-up {:.0} ms ({})",
                quality.samples,
                quality.shadow_size,
                setup.as_secs_f64() * 1e3,
                renderer.gl_info()
            );
            if let Some(dir) = &out {
                for (k, f) in keep {
                    let fast = if quality == Quality::FAST {
                        "_fast"
                    } else {
                        ""
                    };
                    write_png(&f, &dir.join(format!("{name}{fast}_{k}.png")))?;
                }
            }
        }
    }
    Ok(())
}

fn write_png(frame: &Frame, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut encoder = png::Encoder::new(file, frame.width(), frame.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(frame.rgb())?;
    Ok(())
}
