//! MuJoCo's own renderer, offscreen in a headless EGL context (issue 14's groundwork): frames of
//! the paper's two-link arm and of the UR5e show the arm where it is, framed whole, the same
//! frame every time for the same state.
//!
//! Each test says `NOT RUN: <reason>` and passes where this machine has no EGL
//! ([`RenderError::is_unavailable`]), except under CI (`CI` set), whose `.ci/run` installs
//! the packages: there it fails.
//!
//! Tolerances: llvmpipe renders the same commands to the same bytes (measured: 0 of 307 200
//! pixels differed over repeated renders, renderers and threads), so equal states must give
//! equal frames exactly; anything else would be a bug in what is drawn, not noise.
//!
//! `MJ_ILC_RENDER_OUT=DIR` keeps the PNG of a frame that `a_frame_saved_as_png_reads_back`
//! writes (in a temporary folder otherwise), to look at.

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::common;
use common::read_png;
use mj_ilc::mujoco::{
    Camera, Data, Frame, Framing, Model, Quality, RenderError, Renderer, EGL_PACKAGES,
};

const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;

/// The paper's arm hanging straight down, and stretched out along +x (models/two_link.xml: q1
/// from +x, counter-clockwise seen from -y; links 1.0 m and 1.4 m).
const HANGING: [f64; 2] = [-FRAC_PI_2, 0.0];
const STRETCHED: [f64; 2] = [0.0, 0.0];

fn model(file: &str) -> Arc<Model> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(file);
    Arc::new(Model::from_xml_file(&path).unwrap_or_else(|e| panic!("{e}")))
}

/// A renderer, or `None` (after saying `NOT RUN`) where this machine cannot render and CI is
/// not set.
fn renderer(test: &str, model: &Arc<Model>, width: u32, height: u32) -> Option<Renderer> {
    match Renderer::new(Arc::clone(model), width, height) {
        Ok(r) => Some(r),
        Err(e) if e.is_unavailable() && std::env::var_os("CI").is_none() => {
            eprintln!("{test}: NOT RUN: {e}");
            None
        }
        Err(e) => panic!("{test}: {e} (.ci/run installs {EGL_PACKAGES})"),
    }
}

/// The two-link arm with a renderer of WIDTH × HEIGHT, a camera framing both test poses, and a
/// `Data`; `None` (said) where EGL is unavailable.
fn two_link_scene(test: &str) -> Option<(Renderer, Camera, Data)> {
    let m = model("two_link.xml");
    let r = renderer(test, &m, WIDTH, HEIGHT)?;
    let camera = Framing::default()
        .camera(&m, [HANGING, STRETCHED], WIDTH, HEIGHT)
        .unwrap();
    let data = Data::try_new(Arc::clone(&m)).unwrap();
    Some((r, camera, data))
}

/// `data` at configuration `q`, positions computed.
fn at(data: &mut Data, q: &[f64]) {
    data.qpos_mut().copy_from_slice(q);
    data.forward().unwrap();
}

/// The pixel (column, row from the top) where the world point `p` appears, by MuJoCo's free
/// camera model (mjv_updateCamera, mjr_render): up is the world's z tilted with the elevation,
/// the vertical field of view is the model's fovy (45°, the default, in both arms' files), the
/// horizontal one follows from the aspect ratio.
fn project(camera: &Camera, p: [f64; 3], width: u32, height: u32) -> (u32, u32) {
    let (a, e) = (
        camera.azimuth_deg().to_radians(),
        camera.elevation_deg().to_radians(),
    );
    let forward = camera.forward();
    let up = [-e.sin() * a.cos(), -e.sin() * a.sin(), e.cos()];
    let right = [
        forward[1] * up[2] - forward[2] * up[1],
        forward[2] * up[0] - forward[0] * up[2],
        forward[0] * up[1] - forward[1] * up[0],
    ];
    let eye = camera.position();
    let d: Vec<f64> = (0..3).map(|k| p[k] - eye[k]).collect();
    let dot = |v: [f64; 3]| d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
    let depth = dot(forward);
    let half = (45f64.to_radians() / 2.0).tan();
    let aspect = f64::from(width) / f64::from(height);
    let x = 0.5 * f64::from(width) * (1.0 + dot(right) / depth / (aspect * half));
    let y = 0.5 * f64::from(height) * (1.0 - dot(up) / depth / half);
    (x.round() as u32, y.round() as u32)
}

/// The number of pixels that differ, and the largest difference of one channel.
fn difference(a: &Frame, b: &Frame) -> (usize, u8) {
    assert_eq!((a.width(), a.height()), (b.width(), b.height()));
    let mut pixels = 0;
    let mut largest = 0;
    for (pa, pb) in a.rgb().chunks_exact(3).zip(b.rgb().chunks_exact(3)) {
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap();
        pixels += usize::from(d > 0);
        largest = largest.max(d);
    }
    (pixels, largest)
}

/// The share of pixels that are not the colour of the top-left corner (the background there).
fn share_not_background(f: &Frame) -> f64 {
    let bg = f.pixel(0, 0);
    let n = f.rgb().chunks_exact(3).filter(|p| *p != bg).count();
    n as f64 / f64::from(f.width() * f.height())
}

/// Reddish, as the tip masses are (rgba 0.8 0.3 0.2, lit): red well above green and blue.
fn is_tip_mass(p: [u8; 3]) -> bool {
    p[0] > 60 && p[0] > p[1].saturating_add(40) && p[0] > p[2].saturating_add(40)
}

/// Moving the arm changes the frame where the arm was and where it went, and nowhere near
/// neither; the same state renders to the same bytes.
#[test]
fn two_link_frames_differ_where_the_arm_moved_and_repeat_exactly() {
    let test = "two_link_frames_differ_where_the_arm_moved_and_repeat_exactly";
    let Some((mut r, camera, mut data)) = two_link_scene(test) else {
        return;
    };
    at(&mut data, &HANGING);
    let hanging = r.render(&mut data, &camera).unwrap();
    at(&mut data, &STRETCHED);
    let stretched = r.render(&mut data, &camera).unwrap();
    at(&mut data, &HANGING);
    let again = r.render(&mut data, &camera).unwrap();

    assert_eq!(
        difference(&hanging, &again),
        (0, 0),
        "the same state rendered twice"
    );
    let (moved, _) = difference(&hanging, &stretched);
    let share = moved as f64 / f64::from(WIDTH * HEIGHT);
    // Two thin links at about 5 m cover a few per cent of the picture; each pose's links, masses
    // and shadow change at least 0.5 % and far from half of it.
    assert!((0.005..0.5).contains(&share), "{moved} pixels changed");

    // The tip mass, 2.4 m below the shoulder hanging and 2.4 m along +x stretched, is where the
    // camera model puts it, in its colour, and only in its own pose's frame.
    for (q, tip, here, there) in [
        (HANGING, [0.0, 0.0, -2.4], &hanging, &stretched),
        (STRETCHED, [2.4, 0.0, 0.0], &stretched, &hanging),
    ] {
        let (x, y) = project(&camera, tip, WIDTH, HEIGHT);
        assert!(
            is_tip_mass(here.pixel(x, y)),
            "q {q:?}: tip at pixel ({x}, {y}) is {:?}",
            here.pixel(x, y)
        );
        assert!(
            !is_tip_mass(there.pixel(x, y)),
            "q {q:?}: the other pose shows a tip mass at ({x}, {y})"
        );
    }
    // Far from both poses (the lower right of the quarter circle the tip sweeps, 0.6 m off the
    // arc) nothing changes.
    let (x, y) = project(&camera, [2.0, 0.0, -2.0], WIDTH, HEIGHT);
    for dy in 0..5 {
        for dx in 0..5 {
            assert_eq!(
                hanging.pixel(x + dx - 2, y + dy - 2),
                stretched.pixel(x + dx - 2, y + dy - 2),
                "pixel ({x}, {y}) away from the arm changed"
            );
        }
    }
}

/// A frame shows an arm over a background: many colours, the arm a visible part of it, and the
/// framing leaves the border clear.
#[test]
fn a_frame_is_not_one_colour_and_the_arm_is_framed_whole() {
    let test = "a_frame_is_not_one_colour_and_the_arm_is_framed_whole";
    let Some((mut r, camera, mut data)) = two_link_scene(test) else {
        return;
    };
    for q in [HANGING, STRETCHED] {
        at(&mut data, &q);
        let f = r.render(&mut data, &camera).unwrap();
        let colours: std::collections::BTreeSet<&[u8]> = f.rgb().chunks_exact(3).collect();
        // Shaded links and masses give hundreds of colours; one colour is a blank frame.
        assert!(colours.len() > 50, "q {q:?}: {} colours", colours.len());
        let share = share_not_background(&f);
        assert!((0.002..0.5).contains(&share), "q {q:?}: arm covers {share}");
        assert_border_is_background(&f, &format!("two-link q {q:?}"));
    }
}

/// Nothing but background in the outermost 3 pixels: the framing's margin keeps the arm inside.
fn assert_border_is_background(f: &Frame, what: &str) {
    let bg = f.pixel(0, 0);
    let (w, h) = (f.width(), f.height());
    for y in 0..h {
        for x in 0..w {
            let border = x < 3 || y < 3 || x >= w - 3 || y >= h - 3;
            if border {
                assert_eq!(
                    f.pixel(x, y),
                    bg,
                    "{what}: pixel ({x}, {y}) on the border is not background"
                );
            }
        }
    }
}

/// The six-joint UR5e renders too, framed whole in its home pose and stretched out.
#[test]
fn a_six_joint_arm_renders() {
    let test = "a_six_joint_arm_renders";
    let m = model("arms/ur5e.xml");
    assert_eq!(m.nq(), 6);
    let Some(mut r) = renderer(test, &m, WIDTH, HEIGHT) else {
        return;
    };
    let home = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
    let stretched = [0.0; 6];
    let framing = Framing {
        azimuth_deg: 135.0,
        elevation_deg: -25.0,
        margin: 1.1,
    };
    let camera = framing
        .camera(&m, [home, stretched], WIDTH, HEIGHT)
        .unwrap();
    let mut data = Data::try_new(Arc::clone(&m)).unwrap();
    let mut frames = Vec::new();
    for q in [home, stretched] {
        at(&mut data, &q);
        let f = r.render(&mut data, &camera).unwrap();
        let share = share_not_background(&f);
        assert!((0.002..0.5).contains(&share), "q {q:?}: arm covers {share}");
        assert_border_is_background(&f, &format!("UR5e q {q:?}"));
        frames.push(f);
    }
    let (moved, _) = difference(&frames[0], &frames[1]);
    assert!(moved > 1000, "home and stretched differ in {moved} pixels");
}

/// Two renderers on one thread each draw into their own context: interleaving them, and
/// dropping one, leaves the other's frames as they were.
#[test]
fn renderers_on_one_thread_keep_to_their_own_context() {
    let test = "renderers_on_one_thread_keep_to_their_own_context";
    let two_link = model("two_link.xml");
    let ur5e = model("arms/ur5e.xml");
    let Some(mut a) = renderer(test, &two_link, WIDTH, HEIGHT) else {
        return;
    };
    let camera_a = Framing::default()
        .camera(&two_link, [HANGING], WIDTH, HEIGHT)
        .unwrap();
    let mut data_a = Data::try_new(Arc::clone(&two_link)).unwrap();
    at(&mut data_a, &HANGING);
    let first = a.render(&mut data_a, &camera_a).unwrap();

    let mut b = Renderer::new(Arc::clone(&ur5e), 320, 240).unwrap();
    let mut data_b = Data::try_new(Arc::clone(&ur5e)).unwrap();
    data_b.forward().unwrap();
    let camera_b = Camera::model_default(&ur5e);
    let small = b.render(&mut data_b, &camera_b).unwrap();
    assert_eq!((small.width(), small.height()), (320, 240));
    assert_eq!(
        a.render(&mut data_a, &camera_a).unwrap(),
        first,
        "after the other renderer drew"
    );
    drop(b);
    assert_eq!(
        a.render(&mut data_a, &camera_a).unwrap(),
        first,
        "after the other renderer was dropped"
    );

    // A state of another model (even of the same file) is refused, not drawn.
    let other = model("two_link.xml");
    let mut foreign = Data::try_new(other).unwrap();
    assert_eq!(
        a.render(&mut foreign, &camera_a).unwrap_err(),
        RenderError::ForeignData
    );
}

/// A renderer made and used on another thread draws the same frame as one on this thread:
/// MuJoCo's GL loader resolves functions once per process, and they follow each thread's
/// current context.
#[test]
fn a_renderer_on_another_thread_draws_the_same_frame() {
    let test = "a_renderer_on_another_thread_draws_the_same_frame";
    let m = model("two_link.xml");
    let Some(mut here) = renderer(test, &m, WIDTH, HEIGHT) else {
        return;
    };
    let camera = Framing::default()
        .camera(&m, [HANGING, STRETCHED], WIDTH, HEIGHT)
        .unwrap();
    let draw = move |r: &mut Renderer| {
        let mut data = Data::try_new(Arc::clone(r.model())).unwrap();
        at(&mut data, &[-0.3, 0.8]);
        r.render(&mut data, &camera).unwrap()
    };
    let mine = draw(&mut here);
    let m2 = Arc::clone(&m);
    let theirs = std::thread::spawn(move || {
        let mut there = Renderer::new(m2, WIDTH, HEIGHT).unwrap();
        draw(&mut there)
    })
    .join()
    .unwrap();
    assert_eq!(difference(&mine, &theirs), (0, 0));
}

/// The renderer's size is the model's `<visual><global offwidth offheight>` unless asked
/// otherwise; sizes the driver cannot make are refused before MuJoCo sees them.
#[test]
fn frame_sizes_come_from_the_model_or_the_caller() {
    let test = "frame_sizes_come_from_the_model_or_the_caller";
    let m = model("two_link.xml");
    let Some(r) = renderer(test, &m, 64, 48) else {
        return;
    };
    assert_eq!((r.width(), r.height()), (64, 48));
    drop(r);
    assert_eq!(m.offscreen_size(), (640, 480));
    let r = Renderer::at_model_size(Arc::clone(&m)).unwrap();
    assert_eq!((r.width(), r.height()), (640, 480));
    let e = Renderer::new(Arc::clone(&m), 0, 480).unwrap_err();
    assert!(matches!(e, RenderError::EmptyFrame { .. }), "{e}");
    let e = Renderer::new(Arc::clone(&m), 1 << 20, 480).unwrap_err();
    assert!(
        matches!(e, RenderError::FrameTooLarge { .. }) && !e.is_unavailable(),
        "{e}"
    );
    let huge_shadow = Quality {
        samples: 4,
        shadow_size: 1 << 20,
    };
    let e = Renderer::with_quality(Arc::clone(&m), 64, 48, huge_shadow).unwrap_err();
    assert!(matches!(e, RenderError::ShadowTooLarge { .. }), "{e}");
}

/// Without anti-aliasing and shadows the arm is drawn in the same place (the tip mass where the
/// camera model puts it), only its edges and shading differ from the model's quality.
#[test]
fn the_fast_quality_draws_the_same_arm() {
    let test = "the_fast_quality_draws_the_same_arm";
    let m = model("two_link.xml");
    assert_eq!(
        Quality::of_model(&m),
        Quality {
            samples: 4,
            shadow_size: 4096
        },
        "MuJoCo's defaults"
    );
    let Some(mut fine) = renderer(test, &m, WIDTH, HEIGHT) else {
        return;
    };
    let mut fast = Renderer::with_quality(Arc::clone(&m), WIDTH, HEIGHT, Quality::FAST).unwrap();
    assert_eq!(fast.quality(), Quality::FAST);
    let camera = Framing::default()
        .camera(&m, [HANGING, STRETCHED], WIDTH, HEIGHT)
        .unwrap();
    let mut data = Data::try_new(Arc::clone(&m)).unwrap();
    at(&mut data, &STRETCHED);
    let a = fine.render(&mut data, &camera).unwrap();
    let b = fast.render(&mut data, &camera).unwrap();
    let (x, y) = project(&camera, [2.4, 0.0, 0.0], WIDTH, HEIGHT);
    assert!(is_tip_mass(a.pixel(x, y)) && is_tip_mass(b.pixel(x, y)));
    let (differ, _) = difference(&a, &b);
    // Anti-aliasing changes edge pixels, and the links' self-shadowing some shading; the arm
    // covers a few per cent of the frame, so the change is a small, non-zero part of it.
    assert!(
        differ > 0 && (differ as f64) < 0.05 * f64::from(WIDTH * HEIGHT),
        "{differ} pixels differ"
    );
}

fn write_png(frame: &Frame, path: &Path) {
    let file = std::fs::File::create(path).unwrap();
    let mut encoder =
        png::Encoder::new(std::io::BufWriter::new(file), frame.width(), frame.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(frame.rgb()).unwrap();
}

/// A frame written as PNG (rows top-down, as PNG wants them) reads back as the same pixels.
#[test]
fn a_frame_saved_as_png_reads_back() {
    let test = "a_frame_saved_as_png_reads_back";
    let Some((mut r, camera, mut data)) = two_link_scene(test) else {
        return;
    };
    at(&mut data, &[-0.6, 0.9]);
    let frame = r.render(&mut data, &camera).unwrap();

    let tmp = tempfile::tempdir().unwrap();
    let dir = std::env::var_os("MJ_ILC_RENDER_OUT")
        .map_or_else(|| tmp.path().to_path_buf(), PathBuf::from);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("two_link.png");
    write_png(&frame, &path);
    let (w, h, pixels) = read_png(&path);
    assert_eq!((w, h), (WIDTH, HEIGHT));
    assert!(
        pixels == frame.rgb(),
        "the PNG's pixels are not the frame's"
    );
    eprintln!("{test}: wrote {} ({})", path.display(), r.gl_info());
}

/// Where libEGL offers no headless display (no EGL vendor, or no Mesa driver), making a renderer
/// fails with a one-line `EglUnavailable` naming the packages, and the rest of MuJoCo still works.
/// The checks run in a child process (this test binary, filtered to this test, with
/// `MJ_ILC_RENDER_CHILD` set), because EGL is set up once per process.
#[test]
fn without_egl_the_renderer_says_so_in_one_line() {
    if std::env::var_os("MJ_ILC_RENDER_CHILD").is_some() {
        return without_a_gl_driver_the_child_reports_egl_unavailable();
    }
    // The harness names a test by its module path without the crate.
    let path = module_path!();
    let name = match path.split_once("::") {
        Some((_, module)) => format!("{module}::without_egl_the_renderer_says_so_in_one_line"),
        None => "without_egl_the_renderer_says_so_in_one_line".to_string(),
    };
    let exe = std::env::current_exe().unwrap();
    for (var, value) in [
        // glvnd finds no vendor library: no platform, no device.
        (
            "__EGL_VENDOR_LIBRARY_FILENAMES",
            "/nonexistent/egl_vendor.json",
        ),
        // Mesa finds no driver (as without libgl1-mesa-dri).
        ("LIBGL_DRIVERS_PATH", "/nonexistent"),
    ] {
        let out = std::process::Command::new(&exe)
            .args(["--exact", &name, "--nocapture", "--test-threads=1"])
            .env(var, value)
            .env("MJ_ILC_RENDER_CHILD", "1")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && stdout.contains("1 passed"),
            "{var}={value}: child failed\n{stdout}\n{stderr}"
        );
        eprintln!("{var}={value}: {}", stderr.trim());
    }
}

/// The child's part of [`without_egl_the_renderer_says_so_in_one_line`], in a process whose
/// environment hides EGL's vendor library or Mesa's driver.
fn without_a_gl_driver_the_child_reports_egl_unavailable() {
    let m = model("two_link.xml");
    let e = Renderer::new(Arc::clone(&m), WIDTH, HEIGHT).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, RenderError::EglUnavailable { .. }) && e.is_unavailable(),
        "{text}"
    );
    assert!(!text.contains('\n'), "{text}");
    assert!(text.contains("libgl1-mesa-dri"), "{text}");
    // The same answer the second time: EGL is set up once per process.
    assert_eq!(Renderer::new(Arc::clone(&m), WIDTH, HEIGHT).unwrap_err(), e);
    // Simulation does not need EGL.
    let mut data = Data::try_new(m).unwrap();
    data.step().unwrap();
    eprintln!("{text}");
}
