//! `lava-sim`: the simulated UR5e. `lava-sim serve [--config FILE] [--bind ADDR] [--world FILE]
//! [--setup NAME [--seed S]]` (a meal of `lava_sim::meal`: tofu-3, tofu-4, cereal-2cm, ...);
//! `lava-sim dataset --task scoopnet|targetnet|depthnet --n N --seed S --out DIR [--world FILE]`;
//! `lava-sim render-docs --out DIR [--world FILE]` (one image per food kind with its masks).

use anyhow::Context;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "lava-sim",
    about = "A simulated UR5e controller speaking real RTDE"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Serve RTDE, dashboard and script ports until SIGINT or SIGTERM.
    Serve {
        /// Configuration file (TOML); defaults apply without one.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Address to bind, overriding the configuration (e.g. 127.0.0.2).
        #[arg(long)]
        bind: Option<std::net::Ipv4Addr>,
        /// Bowl world and camera configuration (TOML); defaults apply without one.
        #[arg(long)]
        world: Option<PathBuf>,
        /// The workcell (bowl, spoon, camera geometry; TOML); defaults apply without one.
        #[arg(long)]
        workcell: Option<PathBuf>,
        /// Serve the arm only: no bowl world, no camera.
        #[arg(long, conflicts_with = "world")]
        no_world: bool,
        /// Start with a bowl of this set-up (tofu-3, tofu-4, cereal-2cm, ... see `lava_sim::meal`)
        /// instead of the world file's food.
        #[arg(long, conflicts_with = "no_world")]
        setup: Option<String>,
        /// The set-up's seed (placement of chunks and grains).
        #[arg(long, default_value_t = 1, requires = "setup")]
        seed: u64,
        /// Camera frames per second published over iceoryx2.
        #[arg(long, default_value_t = 10.0)]
        camera_hz: f64,
        /// iceoryx2 service of the camera frames.
        #[arg(long, default_value = lava_msg::service::CAMERA_FRAME)]
        camera_service: String,
        /// iceoryx2 service of each frame's ground truth (simulator only; "" for none).
        #[arg(long, default_value = lava_msg::service::SIM_TRUTH)]
        truth_service: String,
        /// Seed of the camera's appearance (colours, light, noise).
        #[arg(long, default_value_t = 1)]
        camera_seed: u64,
    },
    /// Render a training dataset from the simulated bowl world.
    Dataset {
        /// scoopnet, targetnet or depthnet.
        #[arg(long)]
        task: String,
        /// Number of images.
        #[arg(long)]
        n: usize,
        /// Seed: the same seed gives the same files.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// World configuration (TOML); defaults apply without one.
        #[arg(long)]
        world: Option<PathBuf>,
        /// The workcell (TOML); defaults apply without one.
        #[arg(long)]
        workcell: Option<PathBuf>,
    },
    /// Render one image of each food kind, plain and with its masks drawn over it.
    RenderDocs {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// World configuration (TOML); defaults apply without one.
        #[arg(long)]
        world: Option<PathBuf>,
        /// The workcell (TOML); defaults apply without one.
        #[arg(long)]
        workcell: Option<PathBuf>,
    },
}

/// The set-ups `--setup` accepts.
fn setup_names() -> String {
    let mut names: Vec<&str> = lava_sim::meal::all().iter().map(|s| s.name).collect();
    names.push(lava_sim::meal::DEMO.name);
    names.join(", ")
}

fn world_config(
    world: &Option<PathBuf>,
    workcell: &Option<PathBuf>,
) -> anyhow::Result<lava_config::WorldConfig> {
    let workcell =
        lava_config::from_file_or_default::<lava_config::WorkcellFile>(workcell.as_deref())?;
    Ok(lava_config::load_world(world.as_deref(), &workcell)?)
}

fn main() -> anyhow::Result<()> {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    match Cli::parse().command {
        Command::Dataset {
            task,
            n,
            seed,
            out,
            world,
            workcell,
        } => {
            let task = lava_sim::dataset::Task::parse(&task).with_context(|| {
                format!("unknown task {task:?}: scoopnet, targetnet or depthnet")
            })?;
            let cfg = world_config(&world, &workcell)?;
            let report = lava_sim::dataset::write_dataset(&cfg, task, n, seed, &out, true)?;
            println!(
                "{}: {} images, {} labels in {}",
                task.name(),
                report.images,
                report.labels,
                out.display()
            );
            Ok(())
        }
        Command::RenderDocs {
            out,
            world,
            workcell,
        } => {
            let cfg = world_config(&world, &workcell)?;
            for file in lava_sim::dataset::docs::render_docs(&cfg, &out)? {
                println!("{}", file.display());
            }
            Ok(())
        }
        Command::Serve {
            config,
            bind,
            world,
            workcell,
            no_world,
            setup,
            seed,
            camera_hz,
            camera_service,
            truth_service,
            camera_seed,
        } => {
            let mut cfg = match &config {
                Some(path) => lava_config::from_file::<lava_config::SimFile>(path)?,
                None => lava_config::SimConfig::default(),
            };
            if let Some(addr) = bind {
                cfg.bind = addr;
            }
            let server = lava_sim::Server::start(cfg.clone())
                .with_context(|| format!("cannot bind the simulator's ports on {}", cfg.bind))?;
            // SIGINT and SIGTERM end it at once (a script's background job ignores SIGINT
            // unless the process installs a handler).
            ctrlc::set_handler(|| {
                eprintln!("lava-sim: stopped by a signal");
                std::process::exit(0);
            })
            .context("signal handler")?;
            // Kept alive until the process ends.
            let _scene = if no_world {
                None
            } else {
                let base = world_config(&world, &workcell)?;
                let (wcfg, setup_name) = match &setup {
                    Some(name) => {
                        let meal = lava_sim::meal::parse(name).with_context(|| {
                            format!(
                                "--setup: unknown set-up '{name}' (one of {})",
                                setup_names()
                            )
                        })?;
                        (meal.world(&base, seed), name.clone())
                    }
                    None => (base.clone(), "custom".to_owned()),
                };
                let bowl = lava_sim::scene::BowlWorld::new(&wcfg)
                    .context("cannot build the bowl world")?;
                let scene = lava_sim::scene::RealtimeScene::spawn(server.robot.clone(), bowl)
                    .context("cannot start the physics thread")?;
                server.attach_scene(lava_sim::server::SceneLink {
                    world: scene.world.clone(),
                    base,
                    setup: setup_name,
                });
                let feed = lava_sim::camera::feed::CameraFeed::spawn(
                    server.robot.clone(),
                    scene.world.clone(),
                    lava_sim::camera::feed::FeedSettings {
                        camera: wcfg.camera.clone(),
                        service: camera_service.clone(),
                        truth_service: (!truth_service.is_empty()).then(|| truth_service.clone()),
                        rate_hz: camera_hz,
                        seed: camera_seed,
                    },
                )
                .context("cannot start the camera")?;
                tracing::info!(
                    food = wcfg.food.kind.name(),
                    camera_hz,
                    service = %camera_service,
                    "bowl world and camera running"
                );
                Some((scene, feed))
            };
            println!("lava-sim ready on {} (rtde {})", cfg.bind, server.addrs[0]);
            use std::io::Write;
            std::io::stdout().flush()?;
            loop {
                std::thread::park();
            }
        }
    }
}
