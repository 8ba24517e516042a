# medialhex: the two quick-start commands (`make demo`, `make test`) and a few helpers.
# Works on a fresh Debian 12 machine as root: `make` is the only thing it needs first, and
# scripts/bootstrap.sh installs even that when run through bash.
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEMO ?= builtin:short_prism:n=5
SANITIZE_BUILD ?= build-sanitize
SANITIZE_LABELS ?= unit|model
# model.invariance repeats model.pipeline's runs on moved copies: nothing new for the sanitizers.
SANITIZE_EXCLUDE ?= model.invariance

.PHONY: all deps configure build demo test sanitize bench compare hexme clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DMEDIALHEX_BENCH=ON

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/src/app/medialhex run $(DEMO) -o out/demo
	@echo "open out/demo/*.vtu in ParaView, out/demo/mesh.msh in Gmsh; report: out/demo/report.json"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The unit and model tests under AddressSanitizer and UndefinedBehaviorSanitizer, in their own build
# folder; any report fails its test (suppressions for third-party code: tests/sanitize/).
sanitize: deps
	cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMEDIALHEX_SANITIZE=ON
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ctest --output-on-failure -j $(JOBS) -L '$(SANITIZE_LABELS)' -E '$(SANITIZE_EXCLUDE)'

# Runs every benchmark in bench/ and writes docs/benchmarks.md (generated: never edit it by hand).
bench: configure
	cmake --build $(BUILD) --target bench_medial bench_fields bench_network compare_gmsh -j $(JOBS)
	python3 scripts/benchmarks.py $(BUILD)

# Runs only the Gmsh comparison: prints its table and replaces its section of docs/benchmarks.md.
compare: configure
	cmake --build $(BUILD) --target compare_gmsh -j $(JOBS)
	python3 scripts/benchmarks.py --compare $(BUILD)

# Runs every HexMe model in models/hexme (a time limit each) and the copies of each meshed one,
# and writes docs/coverage.md (generated: never edit it by hand).
HEXME_TIMEOUT ?= 300
hexme: build
	python3 scripts/hexme.py $(BUILD) --timeout $(HEXME_TIMEOUT)

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) out
