# aniso: `make demo` and `make test` work on a fresh machine; each sets up what is missing.
SHELL := /bin/bash
CARGO ?= cargo
PREFIX ?= $(CURDIR)/build/prefix
BASE ?= main

.PHONY: all setup demo fresh-check python python-test figures fuzz test test-rust test-ffi test-cpp-host test-figures test-valgrind cpp-host lint doc header install bench bench-compare bench-instructions clean

all: test

setup:
	@scripts/setup.sh
	@scripts/provision-embree.sh >/dev/null

# Renders the paper's brushed cylinder with both models into out/.
demo: setup
	scripts/release-build.sh >/dev/null
	target/release/aniso render --out out
	@echo "images: $(CURDIR)/out/cylinder_microfacet.png, cylinder_ohira.png, cylinder_compare.png"

# `make demo && make test` in a fresh minimal Debian 12 root (a clean clone of committed main,
# only the Rust toolchain mounted in): proves that the project installs all it needs. Not part
# of `make test`; CI runs `make test` this way. Needs root.
fresh-check:
	bash ../shared/tools/fresh-machine-check

test: setup lint test-rust doc test-ffi test-cpp-host test-figures test-valgrind python-test
	@echo "make test: all checks passed"

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	cd python && $(CARGO) fmt -- --check && $(CARGO) clippy --release -q -- -D warnings
	scripts/check-readme.sh

test-rust:
	$(CARGO) test --workspace

# The C ABI: smoke test (shared, static, ASan+UBSan), header as C11/C++17, symbols, soname,
# pkg-config and CMake packages.
test-ffi:
	ffi_tests/run.sh

# Miri cannot be installed here (no nightly component can be fetched), so the unsafe code's
# unit tests, the SIMD suite and the BSDF batches at every level (their gathers) run under
# valgrind memcheck instead: the binaries of `cargo test --workspace`.
test-valgrind: setup
	scripts/valgrind-tests.sh

# libFuzzer through cargo-fuzz, FUZZ_SECONDS (default 60) per target; grows fuzz/corpus.
fuzz: setup
	scripts/fuzz.sh

# Every figure of the paper into figures/ (open figures/index.html).
figures: setup
	scripts/release-build.sh >/dev/null
	target/release/aniso figures --out figures

# A small `aniso figures`, loaded in headless Chromium: every image must decode.
test-figures: setup
	scripts/check-figures-page.sh

# The C++ Embree host: renders the default cylinder through the C ABI into
# out/cpp_host_{microfacet,ohira}.png.
cpp-host: setup
	ffi_tests/cpp_host/run.sh

# The host under ASan+UBSan and valgrind, then its images and highlight centres against
# `aniso render`'s (tolerances in ffi_tests/cpp_host/check.sh).
test-cpp-host: setup
	ffi_tests/cpp_host/check.sh

# The Python package (PyO3, numpy, maturin) installed into a project-local virtual environment.
# Mitsuba 3.9.1 comes along for the plugin's tests; its LLVM backend uses Debian's libllvm19.
VENV := $(CURDIR)/build/venv
python: setup
	test -x $(VENV)/bin/python || python3 -m venv $(VENV)
	$(VENV)/bin/python -m pip install -q --upgrade pip maturin numpy pytest mitsuba==3.9.1
	$(VENV)/bin/python -m pip install -q ./python

# pytest in that environment, from outside the source tree (so the installed package is
# imported); ANISO_LIB lets it compare with the C ABI.
python-test: python
	scripts/release-build.sh >/dev/null
	cd build && ANISO_LIB=$(CURDIR)/target/release/libaniso.so \
	  DRJIT_LIBLLVM_PATH=$${DRJIT_LIBLLVM_PATH:-/usr/lib/x86_64-linux-gnu/libLLVM-19.so} \
	  $(VENV)/bin/python -m pytest -q $(CURDIR)/python/tests

# Regenerates include/aniso.h with the pinned cbindgen; `make test` fails while it is stale.
header:
	ANISO_BLESS=1 $(CARGO) test -q -p aniso-capi --test header

# Installs libaniso, aniso.h, aniso.pc and the CMake package: make install PREFIX=/usr/local
install:
	scripts/install.sh $(PREFIX)

# The C ABI crate's library is also named `aniso`, so its docs go to their own folder.
doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --workspace --exclude aniso-capi --no-deps
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc -p aniso-capi --no-deps --target-dir target/capi-doc

# criterion benchmarks; the run is saved as baseline $(BASE) (default `main`).
CRITERION_BENCHES := --bench kernels --bench ffi --bench bsdf --bench render --bench fit
bench:
	$(CARGO) bench -p aniso-benches $(CRITERION_BENCHES) -- --save-baseline $(BASE)

# Compares a fresh run against a saved baseline: make bench-compare BASE=name
bench-compare:
	$(CARGO) bench -p aniso-benches $(CRITERION_BENCHES) -- --baseline $(BASE)

# Instruction counts under callgrind (benches/benches/instructions.rs), compared with the
# committed benches/instructions.json: fails where one rose by more than 5%.
# `make bench-instructions BLESS=1` writes this run's counts there instead.
GUNGRAUN_VERSION := $(shell sed -n 's/^gungraun = "=\(.*\)"$$/\1/p' benches/Cargo.toml)
GUNGRAUN_RUNNER := .deps/gungraun-$(GUNGRAUN_VERSION)/bin/gungraun-runner
$(GUNGRAUN_RUNNER):
	$(CARGO) install --locked --version $(GUNGRAUN_VERSION) --root .deps/gungraun-$(GUNGRAUN_VERSION) gungraun-runner
bench-instructions: setup $(GUNGRAUN_RUNNER)
	mkdir -p build
	GUNGRAUN_RUNNER=$(CURDIR)/$(GUNGRAUN_RUNNER) $(CARGO) bench -p aniso-benches --bench instructions -- \
	  --output-format=json > build/instructions.jsonl
	python3 scripts/compare-instructions.py benches/instructions.json build/instructions.jsonl $(if $(BLESS),--bless)

clean:
	$(CARGO) clean
	rm -rf build out
