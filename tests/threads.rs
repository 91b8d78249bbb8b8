//! The results do not depend on the number of threads (ARCHITECTURE "Bit-identical on any
//! thread count"): the same run on rayon pools of 1, 2 and 3 threads writes the same bytes. Three
//! threads on a two-core machine still change how rayon and faer split their work, as 64 would
//! on a larger one. faer's global parallelism is left at its default, rayon's current thread
//! count, so a kernel that handed it on to faer would show here.

use std::path::Path;

use hst::cli::{Exit, run_args};

mod common;

/// Runs `f` on a rayon pool of `threads` threads.
fn on<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a rayon pool")
        .install(f)
}

/// The small test bridge with a one-car train (a passage of 310 steps instead of 2888) and,
/// on the fixed base, every path of the 3D model: the modes (block Lanczos on the sparse
/// factor), a receptance and a passage on the full path, a sweep on the modal path (11 modes up
/// to 50 Hz instead of 47 up to 100 Hz), and the EN 1991-2 check with the real trains (its
/// passages in parallel over trains and speeds).
fn case() -> String {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/small-bridge.hst"))
        .expect("the small test bridge");
    let train = "train {
  name = \"one traction car\"
  bogie motor {
    mass = 2380 kg
    pitch_inertia = 1.48e3 kg*m2
    wheelset_mass = 2048 kg
    wheelbase = 3 m
    k1 = 2.45e6 N/m
    c1 = 20e3 N*s/m
    k2 = 2.45e6 N/m
    c2 = 40e3 N*s/m
  }
  car traction {
    mass = 55790 kg
    pitch_inertia = 1.15e6 kg*m2
    length = 22.15 m
    bogie_distance = 14 m
    front = motor
    rear = motor
  }
  consist = [traction]
}
";
    let analyses = "analysis modes { count = 6 }
analysis receptance {
  load = -1 N
  pulse = 0.02 s
  duration = 0.05 s
  dt = 1 ms
  points = [deck.midspan]
}
analysis passage {
  speeds = [100 m/s]
  model = multibody
  unevenness = on
  free_vibration = 0.02 s
  points = [deck.midspan, deck.quarter_span]
}
analysis sweep {
  speeds = 70 m/s .. 100 m/s step 10 m/s
  model = multibody
  modal_cutoff = 50 Hz
  points = [deck.midspan]
}
analysis eurocode {
  line_speed = 160 km/h
  speed_step = 10 m/s
  free_vibration = 0.3 s
  track = direct_fastening
  trains = real
}
";
    let (train_at, uneven_at, analyses_at) = (
        text.find("train = library.paper_hst").expect("the train line"),
        text.find("unevenness {").expect("the unevenness block"),
        text.find("# Paper §4.1: the first four").expect("the analyses"),
    );
    format!(
        "{}{train}\n{}{analyses}",
        &text[..train_at],
        &text[uneven_at..analyses_at]
    )
}

/// The files of a run directory by name; in summary.json the timings (every `seconds` object
/// and every `…_seconds` value) are dropped, the only thing allowed to differ.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("the run wrote its directory")
        .map(|e| {
            let path = e.expect("a directory entry").path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(&path).expect("a written file");
            if name == "summary.json" {
                bytes = common::without_timings(&bytes);
            }
            (name, bytes)
        })
        .collect();
    files.sort();
    files
}

/// The first differing number of two files, for the failure message.
fn first_difference(a: &[u8], b: &[u8]) -> String {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    let split = |s: &str| s.split([',', '\n', ' ', '"']).map(str::to_owned).collect::<Vec<_>>();
    let (x, y) = (split(&a), split(&b));
    match x.iter().zip(&y).position(|(p, q)| p != q) {
        Some(i) => format!("token {i}: {} against {}", x[i], y[i]),
        None => format!("{} tokens against {}", x.len(), y.len()),
    }
}

#[test]
fn a_run_writes_the_same_bytes_on_one_two_and_three_threads() {
    let base = std::env::temp_dir().join(format!("hst-threads-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("case.hst");
    std::fs::write(&file, case()).unwrap();
    let run = |threads: usize| {
        let dir = base.join(format!("out-{threads}"));
        let (file, dir_arg) = (file.to_str().unwrap().to_owned(), dir.to_str().unwrap().to_owned());
        let (code, stderr) = on(threads, move || {
            let (mut out, mut err) = (Vec::new(), Vec::new());
            let code = run_args(&["run", &file, "--out", &dir_arg], &mut out, &mut err);
            (code, String::from_utf8_lossy(&err).into_owned())
        });
        assert_eq!(code, Exit::Ok, "{threads} threads: {stderr}");
        outputs(&dir)
    };
    let one = run(1);
    let names: Vec<&str> = one.iter().map(|(n, _)| n.as_str()).collect();
    for wanted in [
        "modes.csv",
        "modes-01.vtu",
        "receptance.csv",
        "passage-100ms.csv",
        "sweep.csv",
    ] {
        assert!(names.contains(&wanted), "{wanted} missing: {names:?}");
    }
    for threads in [2, 3] {
        let other = run(threads);
        assert_eq!(
            other.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
            names,
            "{threads} threads"
        );
        for ((name, a), (_, b)) in one.iter().zip(&other) {
            assert!(
                a == b,
                "{name} differs on 1 and {threads} threads: {}",
                first_difference(a, b)
            );
        }
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// The soil's kernels on a small mesh (the small bridge's soil costs minutes): the interface's
/// assembly (the lag matrices in parallel), its coupled steps (the history sum by rows in
/// parallel, the LU solve) and the footings' step response, on 1, 2 and 3 threads; per node
/// pair and on the lattice (its FFT history by bands of frequencies, its transforms in
/// parallel).
#[test]
fn the_soil_interface_is_the_same_on_one_two_and_three_threads() {
    use hst::bem::coupling::Storage;
    for storage in [Storage::Pairs, Storage::Lattice] {
        the_soil_interface_is_the_same_with(storage);
    }
}

fn the_soil_interface_is_the_same_with(storage: hst::bem::coupling::Storage) {
    use hst::bem::coupling::Interface;
    use hst::bem::element::surface_mesh;
    use hst::bem::kernels::PAPER_SOIL;
    let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], 1.0, 1.0);
    let dt = 0.5 / PAPER_SOIL.cp;
    let run = || {
        let mut soil = Interface::with_storage(&mesh, PAPER_SOIL, dt, 0.0, storage).unwrap();
        let nf = soil.footprint_nodes().len();
        // The three rigid translations of the footprint.
        let shapes = faer::Mat::<f64>::from_fn(3 * nf, 3, |d, c| if d % 3 == c { 1.0 } else { 0.0 });
        let mut out: Vec<f64> = soil
            .step_response(shapes.as_ref(), 20, &mut |_| false)
            .iter()
            .flat_map(|m| m.col_iter().flat_map(|c| c.iter().copied()).collect::<Vec<_>>())
            .collect();
        let u: Vec<f64> = (0..3 * nf).map(|d| if d % 3 == 2 { -1e-3 } else { 1e-4 }).collect();
        for _ in 0..2 * soil.lag_count() {
            out.extend_from_slice(soil.history_force());
            out.extend_from_slice(soil.advance(&u));
        }
        out
    };
    let one = on(1, run);
    assert!(one.iter().any(|&v| v != 0.0) && one.iter().all(|v| v.is_finite()));
    for threads in [2, 3] {
        let other = on(threads, run);
        assert_eq!(other.len(), one.len());
        let differ = one
            .iter()
            .zip(&other)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(
            differ,
            0,
            "{storage:?}: {differ} of {} numbers differ on {threads} threads",
            one.len()
        );
    }
}
