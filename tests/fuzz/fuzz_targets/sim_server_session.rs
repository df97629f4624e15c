#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lava_sim::fuzz::server_session(data));
