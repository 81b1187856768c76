# zhest: every task. `make run` and `make test` work on a fresh Debian 12
# machine: `deps` installs what is missing first.
CC      ?= cc
PKGS     = libmicrohttpd jansson sqlite3 zlib libcrypto cglm hunspell expat libjpeg
CFLAGS  ?= -O2 -g
VERSION  = 0.1.0
CFLAGS  += -std=c11 -D_GNU_SOURCE -Wall -Wextra -Werror -Iserver -DZHEST_VERSION=\"$(VERSION)\"
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# libmeshoptimizer (the compressed GLB) has no pkg-config file.
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lmeshoptimizer -lpthread -lm
SAN      = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

# How many builds, test files, fuzz harnesses and unit suites make test
# runs at once: one per CPU.
JOBS    ?= $(shell nproc 2>/dev/null || echo 1)

PORT    ?= 8080
BIND    ?= 127.0.0.1
DB      ?= var/zhest.db

# Debian packages: what the daemon builds with, what the tests add, and the
# optional load tools of the benchmarks.
APT_BUILD = build-essential pkg-config libmicrohttpd-dev libjansson-dev libsqlite3-dev \
            zlib1g-dev libssl-dev libcglm-dev libhunspell-dev hunspell-uk libexpat1-dev \
            libmeshoptimizer-dev libjpeg62-turbo-dev
APT_TEST  = libcmocka-dev chromium clang libclang-rt-14-dev wrk
APT_BENCH = wrk nginx-light sqlite3
# make interop: Blender and the numpy its glTF add-on needs.
APT_INTEROP = blender python3-numpy

SRCS     = $(filter-out server/main.c,$(wildcard server/*.c server/*/*.c))
HDRS     = $(wildcard server/*.h server/*/*.h)
OBJS     = $(SRCS:server/%.c=build/obj/%.o)
SAN_OBJS = $(SRCS:server/%.c=build/san/%.o)
UNIT     = $(patsubst tests/unit/%.c,build/%,$(wildcard tests/unit/test_*.c))
BENCH    = $(patsubst tests/bench/%.c,build/%,$(wildcard tests/bench/bench_*.c))
# libFuzzer harnesses (clang): each parser of outside input, with seed
# corpora made from schema/seed, README.md and the tests' files (HamNoSys,
# BVH).
FUZZ     = $(patsubst tests/fuzz/fuzz_%.c,build/fuzz_%,$(wildcard tests/fuzz/fuzz_*.c))
FUZZ_CC ?= clang
FUZZ_SAN = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_OBJS = $(SRCS:server/%.c=build/fuzzobj/%.o)
FUZZ_SECONDS ?= 60
FUZZ_SMOKE_SECONDS ?= 4

.PHONY: all deps deps-build deps-node deps-bench run test unit node-deps node-test bench clean docker \
        fuzz fuzz-smoke stress interop

all: build/zhestd $(WEB_VENDOR)

# Keep the sanitizer objects between runs: every test binary shares them.
.SECONDARY: $(SAN_OBJS) $(FUZZ_OBJS)

# Installs the packages in $(1) that are missing; nothing when all are there.
define apt_install
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing $(2); \
	fi
endef

deps-build:
	$(call apt_install,$(APT_BUILD))

# Node.js may come from Debian (nodejs + npm) or already be there with its
# own npm: only a missing npm command asks for the Debian packages.
deps: deps-build
	$(call apt_install,$(APT_TEST))
	@command -v npm >/dev/null || $(MAKE) --no-print-directory APT_TEST="nodejs npm" deps-node
deps-node:
	$(call apt_install,$(APT_TEST))

deps-bench:
	$(call apt_install,$(APT_BENCH),|| echo "bench: could not install$$missing; those figures are skipped")

node-deps: tests/node_modules/.package-lock.json

tests/node_modules/.package-lock.json: tests/package.json tests/package-lock.json
	@command -v npm >/dev/null || $(MAKE) --no-print-directory APT_TEST="nodejs npm" deps-node
	cd tests && npm ci --no-audit --no-fund
	@touch $@

# The page's meshopt decoder (the compressed GLB), as the meshoptimizer npm
# package ships it: copied, not bundled.
WEB_VENDOR = web/vendor/meshopt_decoder.mjs
$(WEB_VENDOR): tests/node_modules/.package-lock.json
	@mkdir -p $(@D)
	cp tests/node_modules/meshoptimizer/meshopt_decoder.mjs $@

build/obj/%.o: server/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(PKG_CFLAGS) -c $< -o $@

build/san/%.o: server/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -O1 $(SAN) $(PKG_CFLAGS) -c $< -o $@

build/zhestd: server/main.c $(OBJS)
	$(CC) $(CFLAGS) $(PKG_CFLAGS) $^ -o $@ $(PKG_LIBS)

# The daemon under ASan+UBSan for the API tests that look for memory errors:
# make build/zhestd-san && ZHESTD=build/zhestd-san node --test tests/api/sentence.test.mjs
build/zhestd-san: server/main.c $(SAN_OBJS)
	$(CC) $(CFLAGS) -O1 $(SAN) $(PKG_CFLAGS) $^ -o $@ $(PKG_LIBS)

build/test_%: tests/unit/test_%.c $(SAN_OBJS)
	$(CC) $(CFLAGS) -O1 $(SAN) $(PKG_CFLAGS) -Itests/unit $^ -o $@ $(PKG_LIBS) -lcmocka

build/fuzzobj/%.o: server/%.c $(HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 -D_GNU_SOURCE -g -O1 -Iserver -DZHEST_VERSION=\"$(VERSION)\" \
	  -fsanitize=fuzzer-no-link $(FUZZ_SAN) $(PKG_CFLAGS) -c $< -o $@

FUZZ_LINK = $(FUZZ_CC) -std=c11 -D_GNU_SOURCE -g -O1 -Iserver -Wall -Wextra -Werror -fsanitize=fuzzer \
            $(FUZZ_SAN) $(PKG_CFLAGS) $^ -o $@ $(PKG_LIBS)

build/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/inventory.c $(FUZZ_OBJS)
	$(FUZZ_LINK)

# The sequence request through api_handle, with the harness standing in for
# the HTTP server (its accessors), so without net/http.c.
build/fuzz_sequence: tests/fuzz/fuzz_sequence.c $(filter-out build/fuzzobj/net/http.o,$(FUZZ_OBJS))
	$(FUZZ_LINK)

build/fuzz-corpus/.made: tests/fuzz/seeds.mjs $(wildcard schema/seed/*.json) README.md \
                         tests/hamnosys/corpus.tsv tests/unit/test_bvh.c tests/api/recorded.test.mjs \
                         tests/api/vrm0.mjs
	node tests/fuzz/seeds.mjs build/fuzz-corpus
	@touch $@

# Each harness for FUZZ_RUN_SECONDS, JOBS harnesses at once, inputs up to
# 64 KiB (256 KiB for an avatar file: the seed figures are ~90 KB) (the
# corpus it grows stays in build/fuzz-corpus/NAME.work, its log in
# NAME.log); a crash or a leak fails the run with the log's end.
FUZZ_RUNS = $(FUZZ:build/fuzz_%=fuzz-run-%)
.PHONY: $(FUZZ_RUNS)

# The sequence harness opens a seeded database: a copy of the one the node
# tests use, since seeding it under the fuzzer's sanitizers takes 90 s.
fuzz-run-sequence: build/fuzz-corpus/sequence.db
build/fuzz-corpus/sequence.db: build/seed.db
	@mkdir -p $(@D)
	rm -f $@-wal $@-shm
	cp $< $@
$(FUZZ_RUNS): fuzz-run-%: build/fuzz_% build/fuzz-corpus/.made
	@mkdir -p build/fuzz-corpus/$*.work
	@ZHEST_SCHEMA=schema ./$< -max_total_time=$(FUZZ_RUN_SECONDS) -max_len=$(if $(filter gltfin,$*),262144,65536) \
	  -print_final_stats=1 -artifact_prefix=build/fuzz-corpus/$*- build/fuzz-corpus/$*.work build/fuzz-corpus/$* \
	  >build/fuzz-corpus/$*.log 2>&1; rc=$$?; \
	echo "== $< ($(FUZZ_RUN_SECONDS) s)"; \
	grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^Done [0-9]+ runs" build/fuzz-corpus/$*.log; \
	if [ $$rc -ne 0 ]; then tail -40 build/fuzz-corpus/$*.log; exit 1; fi

fuzz: $(FUZZ) build/fuzz-corpus/.made
	@$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_RUNS) FUZZ_RUN_SECONDS=$(FUZZ_SECONDS)

fuzz-smoke: $(FUZZ) build/fuzz-corpus/.made
	@$(MAKE) --no-print-directory -j$(JOBS) $(FUZZ_RUNS) FUZZ_RUN_SECONDS=$(FUZZ_SMOKE_SECONDS)

build/bench_%: tests/bench/bench_%.c $(OBJS)
	$(CC) $(CFLAGS) $(PKG_CFLAGS) $^ -o $@ $(PKG_LIBS)

var:
	mkdir -p $@

run: deps-build build/zhestd $(WEB_VENDOR) | var
	./build/zhestd --bind $(BIND) --port $(PORT) --db $(DB)

# Every build first, JOBS at a time; then the node tests (API over a real
# daemon, the glTF validator, the browser), the fuzz smoke and the cmocka
# unit tests last so that the run ends with their summary.
test: deps node-deps
	$(MAKE) --no-print-directory -j$(JOBS) build/zhestd build/seed.db $(WEB_VENDOR) $(FUZZ) \
	  build/fuzz-corpus/.made $(UNIT)
	$(MAKE) --no-print-directory node-test fuzz-smoke unit

# API tests against a real daemon, the web modules against the shared test
# vectors, and the page in headless Chromium: JOBS files at once (each
# starts its own daemon on a free port, with its own database and folder).
node-test: build/zhestd node-deps build/seed.db $(WEB_VENDOR)
	ZHEST_SEED_DB=build/seed.db node --test --test-concurrency=$(JOBS) tests/api/*.test.mjs tests/web/*.test.mjs tests/meaning/*.test.mjs tests/browser/*.test.mjs

# A database this build created and seeded, copied by the node tests for
# each daemon they start (tests/api/lib.mjs), so the lexicon is synthesised
# once per build and not once per test file.
build/seed.db: build/zhestd $(wildcard schema/*.sql schema/seed/*)
	node tests/api/seed-db.mjs $@

# Every suite runs, JOBS at once, each printed whole when it ends (its log
# in build/NAME.log), even after one fails; the run fails if any did.
UNIT_RUNS = $(UNIT:build/%=unit-run-%)
.PHONY: $(UNIT_RUNS)
$(UNIT_RUNS): unit-run-%: build/%
	@ASAN_OPTIONS=detect_leaks=1 ./$< >$<.log 2>&1 || echo " $<" >>build/unit-failed; echo "== $<"; cat $<.log

unit: $(UNIT)
	@rm -f build/unit-failed; $(MAKE) --no-print-directory -j$(JOBS) $(UNIT_RUNS) || exit 1; \
	if [ -e build/unit-failed ]; then echo "failed:$$(tr -d '\n' <build/unit-failed)"; exit 1; fi

# Figures only, no assertions: C kernels and synthesis, HTTP with wrk (and
# nginx for comparison), and the page in headless Chromium.
bench: deps deps-bench node-deps build/zhestd $(WEB_VENDOR) $(BENCH)
	@for b in $(BENCH); do echo "== $$b"; ./$$b; done
	@for b in tests/bench/*.mjs; do echo "== $$b"; node $$b; done
	@echo "== tests/bench/synth_compare.sh"; tests/bench/synth_compare.sh

# Load and crash tests, on loopback, bounded: wrk at 256 connections for
# STRESS_SECONDS (60) on a motion, a sentence and a search, then
# STRESS_CYCLES (40) kill -9 cycles over a write client, then the peak RSS
# through RSS_SENTENCES (1000) distinct heavy sentences. Figures printed;
# fails on errors under load, a lost acknowledged write or a peak above
# RSS_BOUND_MIB (256).
stress: deps-bench node-deps build/zhestd $(WEB_VENDOR)
	node tests/stress/stress.mjs
	node tests/stress/rss.mjs

# Blender (Debian's package, headless) imports the avatars and a sign's
# animation; its bone positions against the project's FK. Not in test: the
# package is large and Blender slow to start.
interop: deps node-deps build/zhestd
	$(call apt_install,$(APT_INTEROP))
	node --test tests/interop/*.test.mjs

docker:
	docker build -t zhest .

clean:
	rm -rf build
