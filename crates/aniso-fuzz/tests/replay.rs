//! Replays the checked-in fuzz corpora (`fuzz/corpus/<target>`) and every crash ever found
//! (`fuzz/regressions/<target>`) through the harnesses. It does not fuzz afresh: `make fuzz`
//! does.

use std::path::Path;

#[test]
fn corpora_and_regressions_replay_clean() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    for target in aniso_fuzz::TARGETS {
        let mut replayed = 0;
        for folder in ["corpus", "regressions"] {
            let Ok(entries) = std::fs::read_dir(fuzz.join(folder).join(target)) else { continue };
            for entry in entries {
                let path = entry.unwrap().path();
                if path.is_file() && path.file_name().is_some_and(|n| n != ".gitkeep") {
                    aniso_fuzz::run(target, &std::fs::read(&path).unwrap());
                    replayed += 1;
                }
            }
        }
        assert!(replayed > 0, "no corpus for fuzz target {target}: run `make fuzz` and commit fuzz/corpus");
        eprintln!("replayed {replayed} inputs for {target}");
    }
}
