# Developer and CI entry points. `make test` is what CI runs (through .ci/run);
# it installs what it needs first, so a fresh machine passes.

CARGO ?= cargo
WASM_TARGET := wasm32-unknown-unknown
WASM_BENCH := bench/wasm/Cargo.toml
WASM_BENCH_DIR := $(or $(CARGO_TARGET_DIR),target)/wasm-bench

.PHONY: test setup lint unit wasm-smoke bench presets

## Everything: set-up, formatting, clippy (native and wasm32), all tests, and the
## core running as wasm32 under Node.
test: setup lint unit wasm-smoke

## Idempotent set-up: the wasm32 target (clippy and the wasm smoke test need it).
setup:
	@rustup target list --installed | grep -qx $(WASM_TARGET) || rustup target add $(WASM_TARGET)
	@command -v node >/dev/null || { echo "node is needed for the wasm32 smoke test: apt-get install -y nodejs"; exit 1; }

lint:
	$(CARGO) fmt --all --check
	$(CARGO) clippy --all-targets -- -D warnings
	$(CARGO) clippy --lib --target $(WASM_TARGET) -- -D warnings

unit:
	$(CARGO) test

## The simulation core compiled to wasm32 and run once under Node.
wasm-smoke:
	$(CARGO) build --release --target $(WASM_TARGET) --manifest-path $(WASM_BENCH) --target-dir $(WASM_BENCH_DIR)
	node bench/wasm/run.mjs $(WASM_BENCH_DIR)/$(WASM_TARGET)/release/sleigh_wasm_bench.wasm --smoke

## Figures: native speed, SciPy's DOP853 on the same run, wasm32 under Node.
bench: setup
	$(CARGO) bench --bench integrate

presets:
	$(CARGO) run --release --bin sleigh -- presets
