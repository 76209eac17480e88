//! Links Embree 4 with an rpath (see the `embree-link` crate).
fn main() {
    embree_link::emit();
}
