#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lava_rtde::fuzz::client_session(data));
