# raglines: `make demo` builds the package and serves the page; `make test` runs every check.
# Both install what they need (idempotent, quick when already there).

SHELL := /bin/bash
export PATH := $(HOME)/.cargo/bin:$(PATH)

TARGET := wasm32-unknown-unknown
# The CLI must match the wasm-bindgen crate pinned in Cargo.toml exactly.
WASM_BINDGEN_VERSION := $(shell sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' Cargo.toml)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
PORT ?= 8000

export CHROMIUM ?= /usr/bin/chromium
export CHROMEDRIVER ?= /usr/bin/chromedriver
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER := wasm-bindgen-test-runner
export WASM_BINDGEN_TEST_TIMEOUT ?= 600
# The package's two vector builds: wasm simd128, and simd128 with relaxed SIMD (fused
# multiply-adds).
RELAXED_FEATURES := -C target-feature=+simd128,+relaxed-simd
RELAXED := RUSTFLAGS="$(RELAXED_FEATURES)"
# The test builds are compiled by clippy-driver, which lints the crate's own code (the
# workspace members) as it compiles it: `make test`'s lint costs no second compile of the
# crate. Its lints are rustc's warnings, which -D warnings makes errors; the dependencies'
# warnings are capped by cargo as always. No incremental caches: a build from a clean tree
# (CI's) writes them and never reads them, 12% of its compile time.
LINTED := RUSTC_WORKSPACE_WRAPPER=clippy-driver CARGO_INCREMENTAL=0

.PHONY: test demo bench pkg tools browser js-deps lint native-test wasm-test js-test clean \
  lint-native lint-wasm lint-benches \
  packaging-deps part-baseline part-simd part-relaxed

# The builds side by side, each in a target directory of its own (cargo locks a directory
# while it builds): the three releases with their bindings, one after the other and so
# started first, and beside them the native tests and the relaxed build's wasm tests, both
# linted as they compile. The `+` lines hand cargo make's job slots, so the run keeps to two
# jobs on two cores, and a build's single-threaded link or a browser test run leaves its slot
# to another. The package's tests come after the builds, and the one that times the viewer's
# page last of all, alone.
test: tools browser js-deps packaging-deps
	cargo fmt --check
	@# Made first: two cargos creating target/ and a directory in it at once race.
	mkdir -p target/native-test target/wasm-test target/wasm-release
	+$(MAKE) --no-print-directory -j2 --output-sync=target part-relaxed part-simd part-baseline \
	  native-test wasm-test
	+$(MAKE) --no-print-directory js-test

demo: pkg
	node www/serve.mjs $(PORT)

tools:
	@rustup target list --installed | grep -qx $(TARGET) || rustup target add $(TARGET)
	@rustup component list --installed | grep -q '^clippy' || rustup component add clippy
	@rustup component list --installed | grep -q '^rustfmt' || rustup component add rustfmt
	@[ "$$(wasm-bindgen --version 2>/dev/null)" = "wasm-bindgen $(WASM_BINDGEN_VERSION)" ] || \
	  cargo install wasm-bindgen-cli --locked --version $(WASM_BINDGEN_VERSION)

browser:
	@[ -x "$(CHROMIUM)" ] && [ -x "$(CHROMEDRIVER)" ] || { \
	  $(SUDO) apt-get update && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver; }

js-deps: tests/js/node_modules/.installed

tests/js/node_modules/.installed: tests/js/package.json tests/js/package-lock.json
	cd tests/js && npm ci --no-audit --no-fund
	touch $@

lint: tools
	cargo fmt --check
	+$(MAKE) --no-print-directory lint-native lint-wasm lint-benches

# Clippy alone, quicker than a test build (`make test` lints as it builds the tests); the
# benches package (criterion's build) is linted only here.
lint-native: tools
	+cargo clippy --all-targets -- -D warnings
lint-benches: tools
	+cargo clippy -p raglines-benches --all-targets -- -D warnings

# The relaxed build compiles every cfg the other two do (the lanes' simd128 paths included);
# the scalar paths are the native build's.
lint-wasm: tools
	+$(RELAXED) cargo clippy --target $(TARGET) --lib --tests --target-dir target/lint-wasm -- -D warnings

native-test: tools
	+$(LINTED) RUSTFLAGS="-D warnings" cargo test --target-dir target/native-test

# The math tests in the browser, on the relaxed build (what Chromium, Firefox and Node 22
# load): every test. The SIMD and baseline builds, whose code differs only in the kernels'
# lanes, are held to the same accuracy by tests/js/builds.test.mjs, on the package itself.
wasm-test: tools browser
	+$(LINTED) RUSTFLAGS="$(RELAXED_FEATURES) -D warnings" cargo test --target $(TARGET) \
	  --target-dir target/wasm-test

# The three releases differ only in the crate's own target features, which `cargo rustc` hands
# to the crate alone. Its dependencies are compiled once for the three, without them, as the
# standard library is: none has SIMD the crate uses (glam's is in Vec3A, Vec4 and the like,
# which it does not use; simd-adler32's only checksums PNG data). That saves two builds of
# them, 90 core-seconds. One target directory, so one build at a time (the order-only
# prerequisites); each is remade when the crate's sources change.
FEATURES_relaxed := $(RELAXED_FEATURES)
FEATURES_simd := -C target-feature=+simd128
FEATURES_baseline :=
CRATE_SOURCES := Cargo.toml Cargo.lock $(shell find src -type f -not -path 'src/js/*')
target/releases/%.wasm: $(CRATE_SOURCES) | tools
	+cargo rustc --release --target $(TARGET) --lib --target-dir target/wasm-release -- $(FEATURES_$*)
	mkdir -p target/releases
	cp target/wasm-release/$(TARGET)/release/raglines.wasm $@
target/releases/simd.wasm: | target/releases/relaxed.wasm
target/releases/baseline.wasm: | target/releases/simd.wasm

# One build's part of the package: the release, its bindings (wasm-bindgen's web target, with a
# function that replaces a stopped instance, see guard.js), then wasm-opt from the current
# binaryen (npm's; Debian's is old) without the name section. -O1: -O2 made the module 1.3%
# smaller (0.3% gzipped) in three times as long, 19 s a build (BENCHMARKS.md); floats are
# left as they are, so results do not change.
BINDGEN_FLAGS := --target web --experimental-reset-state-function
WASM_OPT := packaging/node_modules/.bin/wasm-opt -O1 --strip-debug --strip-producers --strip-target-features
part-baseline part-simd part-relaxed: part-%: target/parts/%/raglines_bg.wasm
target/parts/%/raglines_bg.wasm: target/releases/%.wasm | packaging/node_modules/.installed
	rm -rf target/parts/$*
	wasm-bindgen $(BINDGEN_FLAGS) --out-dir target/parts/$* --out-name raglines_glue $<
	$(WASM_OPT) target/parts/$*/raglines_glue_bg.wasm -o $@

packaging-deps: packaging/node_modules/.installed

packaging/node_modules/.installed: packaging/package.json packaging/package-lock.json
	cd packaging && npm ci --no-audit --no-fund
	touch $@

# The npm package in pkg/: the three builds share one glue file, as they come from the same
# source; packaging/finish.mjs writes package.json and the inline entry, and trims the glue.
PKG_FILES := raglines.js raglines.d.ts raglines.cjs node.js loading.js inline.d.ts guard.js \
  workers.js workers.d.ts worker.js messages.js three.js three.d.ts render.js io.js \
  element.js element.d.ts gpu.js gpu.d.ts gpu_kernels.js
pkg: part-baseline part-simd part-relaxed
	rm -rf pkg
	mkdir pkg
	cmp target/parts/baseline/raglines_glue.js target/parts/simd/raglines_glue.js
	cmp target/parts/baseline/raglines_glue.js target/parts/relaxed/raglines_glue.js
	cp target/parts/baseline/raglines_glue.js target/parts/baseline/raglines_glue.d.ts pkg/
	cp target/parts/baseline/raglines_bg.wasm pkg/raglines_bg.wasm
	cp target/parts/simd/raglines_bg.wasm pkg/raglines_simd_bg.wasm
	cp target/parts/relaxed/raglines_bg.wasm pkg/raglines_relaxed_bg.wasm
	cp $(addprefix src/js/,$(PKG_FILES)) README.md LICENSE-MIT LICENSE-APACHE pkg/
	node packaging/finish.mjs

# The package's and the viewer's tests two files at a time, the longest (the viewer's) first;
# then the viewer's timed test alone, as it measures how long the page stalls.
JS_TESTS := tests/js/viewer.test.mjs $(filter-out tests/js/viewer%,$(sort $(wildcard tests/js/*.test.mjs)))
js-test: pkg js-deps browser
	node --test --test-concurrency=2 $(JS_TESTS)
	node --test tests/js/viewer-timing.test.mjs

# Benchmarks, measured and never asserted: the scenarios in headless Chromium, then the same
# natively with criterion; prints one table (also in target/bench/table.md, for BENCHMARKS.md).
# benches/gpu.mjs prints the GpuSurface table (on this machine's SwiftShader).
bench: pkg js-deps browser
	cargo bench -p raglines-benches --bench profile -- json
	node benches/browser.mjs
	node benches/gpu.mjs
	cargo bench -p raglines-benches --bench evaluate
	node benches/report.mjs

clean:
	cargo clean
	rm -rf pkg tests/js/node_modules packaging/node_modules
