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
# multiply-adds). Each has its own target directory.
SIMD := RUSTFLAGS="-C target-feature=+simd128"
RELAXED := RUSTFLAGS="-C target-feature=+simd128,+relaxed-simd"

.PHONY: test demo bench pkg tools browser js-deps lint native-test wasm-test js-test clean

test: lint native-test wasm-test js-test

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
	cargo clippy --all-targets -- -D warnings
	@# The relaxed build compiles every cfg the other two do (the lanes' simd128 paths
	@# included); the scalar paths are the native build's.
	$(RELAXED) cargo clippy --target $(TARGET) --lib --tests --target-dir target/relaxed -- -D warnings

native-test:
	cargo test

# The math tests in the browser, on the three builds the package ships: every test on the
# relaxed build (what Chromium, Firefox and Node load), and the crate's own tests (the
# kernels, culling, bindings) with the accuracy sweeps on the other two, whose code differs
# only in the kernels' lanes.
wasm-test: tools browser
	$(RELAXED) cargo test --target $(TARGET) --target-dir target/relaxed
	$(SIMD) cargo test --target $(TARGET) --target-dir target/simd --lib --test suite -- accuracy::
	cargo test --target $(TARGET) --lib --test suite -- accuracy::

# wasm-bindgen's web target, with a function that replaces a stopped instance (guard.js).
BINDGEN_FLAGS := --target web --experimental-reset-state-function
# The npm package: wasm-bindgen's web target, package.json from pkg.json + Cargo.toml's version.
MAKE_PACKAGE_JSON := const fs = require("fs"); \
  const version = /^version = "(.*)"/m.exec(fs.readFileSync("Cargo.toml", "utf8"))[1]; \
  const { name, ...rest } = JSON.parse(fs.readFileSync("pkg.json", "utf8")); \
  fs.writeFileSync("pkg/package.json", JSON.stringify({ name, version, ...rest }, null, 2) + "\n");
pkg: tools
	cargo build --release --target $(TARGET) --lib
	$(SIMD) cargo build --release --target $(TARGET) --lib --target-dir target/simd
	$(RELAXED) cargo build --release --target $(TARGET) --lib --target-dir target/relaxed
	rm -rf pkg target/simd/bindgen target/relaxed/bindgen
	wasm-bindgen $(BINDGEN_FLAGS) --out-dir pkg --out-name raglines_glue target/$(TARGET)/release/raglines.wasm
	mv pkg/raglines_glue_bg.wasm pkg/raglines_bg.wasm
	@# The builds come from the same source, so they share one glue file.
	for build in simd relaxed; do \
	  wasm-bindgen $(BINDGEN_FLAGS) --out-dir target/$$build/bindgen --out-name raglines_glue \
	    target/$$build/$(TARGET)/release/raglines.wasm && \
	  cmp pkg/raglines_glue.js target/$$build/bindgen/raglines_glue.js && \
	  cp target/$$build/bindgen/raglines_glue_bg.wasm pkg/raglines_$${build}_bg.wasm || exit 1; \
	done
	rm -f pkg/raglines_glue_bg.wasm.d.ts
	node -e '$(MAKE_PACKAGE_JSON)'
	cp src/js/raglines.js src/js/raglines.d.ts src/js/guard.js src/js/workers.js src/js/workers.d.ts src/js/worker.js src/js/messages.js README.md pkg/

js-test: pkg js-deps browser
	node --test tests/js/

# Benchmarks, measured and never asserted: the scenarios in headless Chromium, then the same
# natively with criterion; prints one table (also in target/bench/table.md, for BENCHMARKS.md).
bench: pkg js-deps browser
	cargo bench --bench profile -- json
	node benches/browser.mjs
	cargo bench --bench evaluate
	node benches/report.mjs

clean:
	cargo clean
	rm -rf pkg tests/js/node_modules
