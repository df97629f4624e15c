#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use lava_msg::{ports, service, PrimitiveCommand};
use lava_system_tests::controller::PublisherProcess;
#[test]
fn scratch() {
    let node = ports::node().unwrap();
    let sub = ports::subscriber::<PrimitiveCommand>(
        &node,
        &service::scoped("scr", service::PRIMITIVE_COMMAND),
    )
    .unwrap();
    let mut p = PublisherProcess::start("scr");
    let seq = p.send(3, [0.03, 0.0, 0.0]);
    println!("sent {seq}");
    for _ in 0..100 {
        match sub.receive() {
            Ok(Some(s)) => println!("got {:?}", *s.payload()),
            Ok(None) => {}
            Err(e) => println!("err {e:?}"),
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
}
