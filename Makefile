# Zermelo — ship weather-routing optimiser.  Plain Makefile (see README.md).
# SPDX-License-Identifier: MIT
#
#   make            library + command-line program in $(BUILD)/
#   make check      install deps, build, run every test, then again under ASan+UBSan
#                   (CHECK_SANITIZE=0: the plain run only)
#   make demo       install deps, build, run the bundled example
#   make bench      report solver throughput (not a test)
#   make SANITIZE=address,undefined BUILD=build-san test
#   make WERROR=1   treat warnings as errors (CI)

BUILD    ?= build
CC       ?= cc
OPT      ?= -O2
SANITIZE ?=
WERROR   ?=
CHECK_SANITIZE ?= 1

# These are read when make starts, so a make that installs the packages
# (deps) cannot use them: check and demo run deps, then a new make for the
# build.  PKG_OK records whether they were there when this make started.
PKGS     := gsl inih netcdf hdf5 libdeflate udunits proj nlopt
PKG_OK   := $(shell pkg-config --exists $(PKGS) 2>/dev/null && echo yes)
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
# ecCodes: Debian's eccodes.pc is broken (formats.md 5), link it directly.
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null) -leccodes
TEST_CFLAGS := $(shell pkg-config --cflags criterion 2>/dev/null)
TEST_LIBS   := $(shell pkg-config --libs criterion 2>/dev/null)

WARN := -Wall -Wextra -Wshadow -Wconversion -Wdouble-promotion -Wstrict-prototypes \
        -Wmissing-prototypes -Wwrite-strings -Wcast-qual -Wundef -Wformat=2 -Wno-sign-conversion
ifneq ($(WERROR),)
WARN += -Werror
endif

# OpenMP (GCC's libgomp) parallelises the response-model builds (and POSIX
# threads the router's edge evaluations, route_search.c); results do not
# depend on the thread count.
CFLAGS_ALL := -std=c11 -D_DEFAULT_SOURCE $(OPT) -g -fopenmp $(WARN) -Iinclude $(PKG_CFLAGS) $(CFLAGS)
LDFLAGS_ALL := -fopenmp $(LDFLAGS)
ifneq ($(SANITIZE),)
CFLAGS_ALL += -fsanitize=$(SANITIZE) -fno-sanitize-recover=all -fno-omit-frame-pointer
LDFLAGS_ALL += -fsanitize=$(SANITIZE)
endif

LIB_SRC  := $(wildcard src/core/*.c src/physics/*.c src/weather/*.c src/geography/*.c src/routing/*.c src/formats/*.c)
CLI_SRC  := $(wildcard src/cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c)

LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.c=$(BUILD)/obj/%.o)
DEPS     := $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_OBJ:.o=.d)

LIB   := $(BUILD)/libzermelo.a
CLI   := $(BUILD)/zermelo
TESTS := $(BUILD)/zermelo-tests

.PHONY: all deps check test demo bench clean format format-check tsan pkg-present
all: $(LIB) $(CLI)

deps:
	@sh scripts/install-deps

# A build without the packages (or in the make that installed them) says
# so, instead of failing on the first missing header.
pkg-present:
	@test -n "$(PKG_OK)" || { echo "make: the packages Zermelo builds with ($(PKGS)) were not installed when make started:" >&2; \
	    echo "make: run 'make deps' first (make demo and make check do it themselves)" >&2; exit 1; }
$(LIB_OBJ) $(CLI_OBJ) $(TEST_OBJ): | pkg-present

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -MMD -MP -c $< -o $@

$(BUILD)/obj/tests/%.o: tests/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(TEST_CFLAGS) -DZM_SOURCE_DIR='"$(CURDIR)"' -DZM_CLI_PATH='"$(abspath $(CLI))"' -MMD -MP -c $< -o $@

# The response-model cache (src/physics/response_io.c) keys its files on
# a hash of the physics sources and of the compiler and flags, so that a
# model built by other code is never read back; the object depends on
# those sources, so that it is rebuilt (with the new hash) when they change.
PHYSICS_SRC  := $(sort $(wildcard src/core/*.c src/core/*.h src/physics/*.c src/physics/*.h include/zermelo/*.h))
PHYSICS_HASH := $(shell (cat $(PHYSICS_SRC); $(CC) --version 2>/dev/null | head -1; echo '$(CFLAGS_ALL)') | sha256sum | cut -c1-16)
$(BUILD)/obj/src/physics/response_io.o: $(PHYSICS_SRC) Makefile
$(BUILD)/obj/src/physics/response_io.o: CFLAGS_ALL += -DZM_PHYSICS_HASH='"$(PHYSICS_HASH)"'

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	ar rcs $@ $^

$(CLI): $(CLI_OBJ) $(LIB)
	$(CC) $(LDFLAGS_ALL) -o $@ $(CLI_OBJ) $(LIB) $(PKG_LIBS) -lm

$(TESTS): $(TEST_OBJ) $(LIB)
	$(CC) $(LDFLAGS_ALL) -o $@ $(TEST_OBJ) $(LIB) $(TEST_LIBS) $(PKG_LIBS) -lm

# Run the suite once (in this BUILD/SANITIZE configuration); the CLI's
# response-model cache in $(BUILD)/test-cache, never in the user's home.
test: $(TESTS) $(CLI)
	@echo "== tests ($(if $(SANITIZE),sanitize=$(SANITIZE),plain)) in $(BUILD)"
	ZERMELO_CACHE_DIR=$(CURDIR)/$(BUILD)/test-cache OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 ./$(TESTS) --jobs=2

# What CI and the README call: plain build and tests, then the sanitizer
# build (skipped with CHECK_SANITIZE=0, as scripts/fresh-machine-check does).
# Each run is a new make, which reads pkg-config after deps.
check: deps
	$(MAKE) --no-print-directory test
ifneq ($(CHECK_SANITIZE),0)
	$(MAKE) --no-print-directory test BUILD=$(BUILD)-san SANITIZE=address,undefined OPT=-O1
else
	@echo "== sanitizer build skipped (CHECK_SANITIZE=0)"
endif

demo: deps
	$(MAKE) --no-print-directory all
	./$(CLI) table --ship ships/bulker-185.ship --condition loaded --vary hs=0:8:1 --vary wave-rel=0:180:30 --t1-from-hs
	@test -f forecasts/north-atlantic-storm.nc || ./$(CLI) synth --scenario north-atlantic-storm --out forecasts/north-atlantic-storm.nc
	./$(CLI) route --ship ships/bulker-185.ship --forecast forecasts/north-atlantic-storm.nc \
	    --from 49.3,-6.0 --to 40.45,-73.8 --depart 2026-01-10T12:00Z --resolution 1 \
	    --out $(BUILD)/demo-route.geojson --out $(BUILD)/demo-route.rtz --out $(BUILD)/demo-route.csv
	./$(CLI) compare --ship ships/bulker-185.ship --forecast forecasts/north-atlantic-storm.nc \
	    --from 49.3,-6.0 --to 40.45,-73.8 --depart 2026-01-10T12:00Z --resolution 2 \
	    --eta 2026-01-19T18:00Z
	@echo "The storm blocks that great circle; on the same forecast, Lisbon to Bermuda:"
	./$(CLI) compare --ship ships/bulker-185.ship --forecast forecasts/north-atlantic-storm.nc \
	    --from 38.6,-9.6 --to 32.4,-64.5 --depart 2026-01-10T12:00Z --resolution 2 \
	    --eta 2026-01-19T00:00Z

# The demo voyage at three resolutions, minimum time and minimum fuel at a
# deadline, each with its search statistics (wall time, edges, peak
# memory): reported, not timed tests.
bench: all
	./$(CLI) bench
	@test -f forecasts/north-atlantic-storm.nc || ./$(CLI) synth --scenario north-atlantic-storm --out forecasts/north-atlantic-storm.nc
	@for r in 1 0.25 0.1; do ./$(CLI) route --ship ships/bulker-185.ship \
	    --forecast forecasts/north-atlantic-storm.nc --from 49.3,-6.0 --to 40.45,-73.8 \
	    --depart 2026-01-10T12:00Z --resolution $$r --stats --quiet | grep -E '^(models|search|minimum)'; done
	@for r in 1 0.25 0.1; do ./$(CLI) route --ship ships/bulker-185.ship \
	    --forecast forecasts/north-atlantic-storm.nc --from 49.3,-6.0 --to 40.45,-73.8 \
	    --depart 2026-01-10T12:00Z --resolution $$r --objective fuel --eta 2026-01-19T18:00Z \
	    --stats --quiet | grep -E '^(models|search|minimum)'; done

# ThreadSanitizer on the route search's helper threads (not part of check:
# Criterion's runner cannot start under ThreadSanitizer).
tsan: | pkg-present
	@mkdir -p build-tsan
	$(CC) -std=c11 -D_DEFAULT_SOURCE -O1 -g -fsanitize=thread -Iinclude $(PKG_CFLAGS) \
	    tests/tsan_route_search.c src/routing/route_search.c src/geography/geodesic.c \
	    src/core/error.c -o build-tsan/tsan_route_search $(PKG_LIBS) -lpthread
	TSAN_OPTIONS=halt_on_error=1 ./build-tsan/tsan_route_search

format:
	clang-format -i $(LIB_SRC) $(CLI_SRC) $(TEST_SRC) include/zermelo/*.h src/*/*.h

format-check:
	clang-format --dry-run --Werror $(LIB_SRC) $(CLI_SRC) $(TEST_SRC) include/zermelo/*.h

clean:
	rm -rf $(BUILD) $(BUILD)-san

-include $(DEPS)
