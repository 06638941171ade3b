//! The bag reader: the first byte picks what the rest is, a
//! `metadata.yaml`, an MCAP file or a sqlite3 file (the others then
//! well-formed), written to a scratch directory and read.
#![no_main]

use libfuzzer_sys::fuzz_target;

const METADATA: &str = "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: STORAGE\n  relative_file_paths: [FILE]\n  topics_with_message_count: []\n";

fuzz_target!(|data: &[u8]| {
    let Some((&kind, rest)) = data.split_first() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("fd_fuzz_bag_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    match kind % 3 {
        0 => std::fs::write(dir.join("metadata.yaml"), rest).unwrap(),
        1 => {
            let meta = METADATA.replace("STORAGE", "mcap").replace("FILE", "data.mcap");
            std::fs::write(dir.join("metadata.yaml"), meta).unwrap();
            std::fs::write(dir.join("data.mcap"), rest).unwrap();
        }
        _ => {
            let meta = METADATA.replace("STORAGE", "sqlite3").replace("FILE", "data.db3");
            std::fs::write(dir.join("metadata.yaml"), meta).unwrap();
            std::fs::write(dir.join("data.db3"), rest).unwrap();
        }
    }
    let _ = formation_drag_ros::bag::BagReader::open(&dir).map(|b| b.count());
});
