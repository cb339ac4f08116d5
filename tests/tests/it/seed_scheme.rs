//! One seed scheme across the workspace (`sneak-seed`): every crate's random streams are named by
//! tags listed in its `TAGS` table, and no two tags anywhere share a name or an id — two crates
//! that picked the same tag would draw the same numbers for unrelated things.

use std::collections::BTreeMap;

#[test]
fn seed_tags_are_distinct_across_the_workspace() {
    let tables: &[(&str, &[sneak_seed::Tag])] = &[
        ("sneak-sim", sneak_sim::seed::TAGS),
        ("sneak-scenes", sneak_scenes::seed::TAGS),
        ("sneak-footsteps", sneak_footsteps::seed::TAGS),
        ("sneak-gen", sneak_gen::seeds::TAGS),
        ("sneak-train", sneak_train::seeds::TAGS),
    ];
    let (mut names, mut ids) = (BTreeMap::new(), BTreeMap::new());
    for (krate, tags) in tables {
        assert!(!tags.is_empty(), "{krate} lists no tags");
        for t in *tags {
            let prefix = t.name().split('/').next().unwrap_or("");
            assert_eq!(
                format!("sneak-{prefix}"),
                *krate,
                "tag {:?} is named outside its crate's prefix",
                t.name()
            );
            if let Some(other) = names.insert(t.name(), *krate) {
                panic!("tag {:?} in both {other} and {krate}", t.name());
            }
            if let Some(other) = ids.insert(t.id(), t.name()) {
                panic!(
                    "tags {other:?} and {:?} share the id {:#x}",
                    t.name(),
                    t.id()
                );
            }
        }
    }
}
