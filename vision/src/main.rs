//! `lava-vision`: the vision coprocessor. Its networks (ScoopNet, TargetNet, DepthNet) and the
//! iceoryx2 publisher arrive with later issues; until then the binary says so and exits 2.

fn main() {
    eprintln!("lava-vision: the vision pipeline is not built yet (see the networks issue)");
    std::process::exit(2);
}
