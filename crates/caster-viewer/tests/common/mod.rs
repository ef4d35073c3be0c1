//! Reading recordings back, shared by the viewer's test files.
#![allow(dead_code)] // each test file uses a different part

use rerun::log::{Chunk, LogMsg};

/// Every message of an `.rrd` file.
pub fn decode(path: &std::path::Path) -> Vec<LogMsg> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    rerun::external::re_log_encoding::DecoderApp::decode_eager(file)
        .unwrap()
        .map(Result::unwrap)
        .collect()
}

/// The recording's (not the blueprint's) chunks.
pub fn chunks(msgs: &[LogMsg]) -> Vec<Chunk> {
    msgs.iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(store, arrow) if store.is_recording() => {
                Some(Chunk::from_arrow_msg(arrow).unwrap())
            }
            _ => None,
        })
        .collect()
}

/// The values of the scalar series at entity `path`.
pub fn scalars(chunks: &[Chunk], path: &str) -> Vec<f64> {
    chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == format!("/{path}"))
        .flat_map(|c| {
            c.iter_component::<rerun::components::Scalar>("Scalars:scalars".into())
                .flat_map(|vals| vals.iter().map(|s| s.0.0).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The names in the recording's properties (`RecordingInfo:name`), which
/// the viewer lists the recording by.
pub fn recording_names(chunks: &[Chunk]) -> Vec<String> {
    chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == "/__properties")
        .flat_map(|c| {
            c.iter_component::<rerun::components::Name>("RecordingInfo:name".into())
                .flat_map(|n| n.iter().map(ToString::to_string).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The texts of component `component` (e.g. `Arrows3D:labels`,
/// `TextLog:text`) at entity `path`.
pub fn texts(chunks: &[Chunk], path: &str, component: &'static str) -> Vec<String> {
    chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == format!("/{path}"))
        .flat_map(|c| {
            c.iter_component::<rerun::components::Text>(component.into())
                .flat_map(|t| {
                    t.iter()
                        .map(|x| x.as_ref().to_owned())
                        .collect::<Vec<String>>()
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The positions of the points at entity `path` (`Points3D:positions`).
pub fn positions(chunks: &[Chunk], path: &str) -> Vec<[f32; 3]> {
    chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == format!("/{path}"))
        .flat_map(|c| {
            c.iter_component::<rerun::components::Position3D>("Points3D:positions".into())
                .flat_map(|p| p.iter().map(|x| [x.x(), x.y(), x.z()]).collect::<Vec<_>>())
                .collect::<Vec<_>>()
        })
        .collect()
}
