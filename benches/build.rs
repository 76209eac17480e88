//! Links Embree 4 with an rpath for the render benchmark (see the `embree-link` crate).
fn main() {
    embree_link::emit();
}
