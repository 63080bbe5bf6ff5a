//! A plant served over a socket (protocol 1, `docs/reference/socket-protocol.md`): any MJCF or
//! URDF file, stepped by this tool's own MuJoCo plant, one thread per connection.
//!
//! ```text
//! cargo run --release --example socket_plant -- MODEL ADDRESS [--joints A,B,..] [--no-motor-limits] [--servos]
//! mj_ilc --plant-socket ADDRESS --nominal MODEL     # in another shell
//! ```
//!
//! ADDRESS is `unix:PATH` or `tcp:HOST:PORT` (port 0: any free one). With `--servos` the arm's own
//! position servos stay on and its steps take `q_ref` (a controller of `learning.output:
//! "reference"`); without, they take `tau`. It prints `listening on ADDRESS` once it accepts
//! connections, then serves until it is killed.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use mj_ilc::plant::socket::{serve, Listener, SocketAddress};
use mj_ilc::plant::{load_arm_chain, PlantFactory, PlantOptions};

type Error = Box<dyn std::error::Error + Send + Sync>;

/// What to serve: the model, its chain, whether its motors clamp.
#[derive(Clone)]
struct Served {
    model: PathBuf,
    joints: Option<Vec<String>>,
    options: PlantOptions,
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("socket_plant: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Error> {
    let usage =
        "usage: socket_plant MODEL ADDRESS [--joints A,B,..] [--no-motor-limits] [--servos]";
    let mut args = std::env::args().skip(1);
    let (Some(model), Some(address)) = (args.next(), args.next()) else {
        return Err(usage.into());
    };
    let address: SocketAddress = address.parse()?;
    let mut served = Served {
        model: PathBuf::from(model),
        joints: None,
        options: PlantOptions::default(),
    };
    while let Some(flag) = args.next() {
        match flag.as_str() {
            "--joints" => {
                let names = args.next().ok_or(usage)?;
                served.joints = Some(names.split(',').map(str::to_string).collect());
            }
            "--no-motor-limits" => served.options.motor_limits = false,
            "--servos" => served.options.servos = true,
            _ => return Err(format!("{flag}: unknown; {usage}").into()),
        }
    }
    // Loaded once before listening, so that a model that cannot be served is refused at once.
    load_arm_chain(Some(&served.model), served.joints.as_deref(), 1e-3)?.plant(served.options)?;
    let listener = Listener::bind(&address)?;
    println!("listening on {}", listener.address()?);
    std::io::stdout().flush()?;
    loop {
        let stream = listener.accept()?;
        let served = served.clone();
        std::thread::spawn(move || {
            // The plant is made at hello, stepped at the client's dt.
            let result = serve(stream, |dt| {
                let arm = load_arm_chain(Some(&served.model), served.joints.as_deref(), dt)?;
                Ok(arm.plant(served.options)?)
            });
            if let Err(e) = result {
                eprintln!("socket_plant: a connection ended: {e}");
            }
        });
    }
}
