# Developer and CI entry points. `make test` is what CI runs (through .ci/run);
# it installs what it needs first, so a fresh machine passes.

CARGO ?= cargo
WASM_TARGET := wasm32-unknown-unknown
WASM_BENCH := bench/wasm/Cargo.toml
WASM_BENCH_DIR := $(or $(CARGO_TARGET_DIR),target)/wasm-bench

PORT ?= 8080
WASM_OUT := $(or $(CARGO_TARGET_DIR),target)/$(WASM_TARGET)/release/chaplygin_sleigh.wasm

.PHONY: test setup lint unit wasm-smoke bench bench-venv presets web serve browser

# UI snapshots render on the CPU through Mesa's lavapipe (Vulkan).
LAVAPIPE := /usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_ICD_FILENAMES ?= $(if $(wildcard $(LAVAPIPE)),$(LAVAPIPE),)
# Headless: give the window-system libraries a runtime directory to find.
export XDG_RUNTIME_DIR ?= /tmp/xdg-runtime-$(shell id -u)

## Everything: set-up, formatting, clippy (native and wasm32), all Rust tests (physics,
## CLI, UI through egui_kittest), the core as wasm32 under Node, and the built page
## in headless Chromium on WebGPU and on WebGL2.
test: setup lint unit wasm-smoke web browser

## Idempotent set-up (scripts/setup.sh): wasm32 target, wasm-bindgen CLI, Debian
## packages (lavapipe, Chromium, binaryen), the browser tests' npm packages.
setup:
	@scripts/setup.sh

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --all-targets -- -D warnings
	$(CARGO) clippy --lib --target $(WASM_TARGET) -- -D warnings

unit:
	@mkdir -p $(XDG_RUNTIME_DIR) && chmod 700 $(XDG_RUNTIME_DIR)
	$(CARGO) test
	$(CARGO) check --no-default-features --bin sleigh

## The simulation core compiled to wasm32 and run once under Node.
wasm-smoke:
	$(CARGO) build --release --target $(WASM_TARGET) --manifest-path $(WASM_BENCH) --target-dir $(WASM_BENCH_DIR)
	node bench/wasm/run.mjs $(WASM_BENCH_DIR)/$(WASM_TARGET)/release/sleigh_wasm_bench.wasm --smoke

## Figures: the integrator (native, SciPy's DOP853 on the same run, wasm32 under
## Node), the app's frame time (simulation, UI, GPU upload; bundle size) and the
## page's first frame and frame rates in headless Chromium (bench/page.mjs), and
## steering: the best open-loop plans an offline search finds for the straight
## blades' seeded goals (plans that can pump too), how near the best plans around
## its own the controller is on the rotated blade, and how much energy pumping
## puts in (benches/steer_bound.rs, about twelve minutes), and the old
## controller against the new on seeded goal sets (bench/steer_table.py, about
## 30 minutes on two cores).
bench: setup bench-venv web
	SLEIGH_PYTHON=$(abspath $(BENCH_VENV))/bin/python $(CARGO) bench --bench integrate
	$(CARGO) bench --bench frame
	node bench/page.mjs
	$(CARGO) bench --bench steer_bound
	$(CARGO) build --release --bin sleigh
	python3 bench/steer_table.py $(or $(CARGO_TARGET_DIR),target)/release/sleigh

## SciPy for the benchmark's comparison, in a virtual environment of its own
## (installed once; Debian's python3 has venv and pip reaches PyPI).
BENCH_VENV := $(or $(CARGO_TARGET_DIR),target)/bench-venv
bench-venv:
	@$(BENCH_VENV)/bin/python -c 'import scipy' 2>/dev/null || { python3 -m venv $(BENCH_VENV) && $(BENCH_VENV)/bin/pip install -q scipy; }

## wasm-opt's level for the bundle: -O2 takes about 85 s here (binaryen as npm's
## JavaScript build, one thread) and makes the wasm 12% smaller gzipped (3.15 ->
## 2.78 MB); -Os and -Oz come out larger gzipped. `make serve WASM_OPT=none` skips it.
WASM_OPT ?= -O2

## The web bundle in dist/: the app compiled to wasm32, bound with wasm-bindgen,
## optimised with wasm-opt (npm's binaryen: Debian's version 108 breaks the
## externref table wasm-bindgen emits), and the page's static files.
web:
	@scripts/setup.sh --web
	$(CARGO) build --lib --release --target $(WASM_TARGET)
	rm -rf dist && mkdir -p dist
	wasm-bindgen --target web --no-typescript --out-dir dist $(WASM_OUT)
	$(if $(filter none,$(WASM_OPT)),@echo "wasm-opt skipped (WASM_OPT=none)",node_modules/.bin/wasm-opt $(WASM_OPT) --enable-reference-types --enable-multivalue --enable-mutable-globals --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext dist/chaplygin_sleigh_bg.wasm -o dist/chaplygin_sleigh_bg.wasm)
	cp index.html web/* dist/

## The page in headless Chromium (needs dist/ from `make web`); the share test
## compares the page's CSV export with the `sleigh` command line's run.
SLEIGH_BIN := $(or $(CARGO_TARGET_DIR),target)/debug/sleigh
browser:
	$(CARGO) build --bin sleigh
	SLEIGH_BIN=$(abspath $(SLEIGH_BIN)) node --test --test-concurrency=1 tests/browser/

## Build and serve the page at http://127.0.0.1:$(PORT) (PORT=... for another port).
serve: web
	@echo "serving http://127.0.0.1:$(PORT)"
	python3 -m http.server $(PORT) --bind 127.0.0.1 --directory dist

presets:
	$(CARGO) run --release --bin sleigh -- presets
