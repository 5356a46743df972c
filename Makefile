# inflatable — build, test, install. See README.
#   make                 library, command-line tool, tests, benchmarks, examples
#   make test            build and run every test; ends with "N passed, N failed"
#   make SAN=1 test      with address and undefined-behaviour sanitizers
#   make BLAS=openblas   dense kernels of the Cholesky from OpenBLAS/LAPACK
#   make demo            the full flow on the built-in target (see README)
#   make install PREFIX=/usr/local
#   make BUILD=dir       build into another directory (default build)

CC      ?= cc
CXX     ?= c++
# objects built without BLAS are not rebuilt when only BLAS changes: its own directory
ifeq ($(BLAS),openblas)
  BUILD ?= build-openblas
endif
BUILD   ?= build
PREFIX  ?= /usr/local
OPT     ?= -O2
WARN    := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
CFLAGS_ALL := -std=c11 $(OPT) -g $(WARN) -D_POSIX_C_SOURCE=200809L -I. $(CFLAGS)
LDLIBS_ALL := -lm -lpthread $(LDLIBS)

ifeq ($(SAN),1)
  OPT := -O1
  CFLAGS_ALL += -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
  LDFLAGS += -fsanitize=address,undefined
endif
ifeq ($(BLAS),openblas)
  CFLAGS_ALL += -DINFL_USE_BLAS=1
  LDLIBS_ALL += -lopenblas -llapack
endif

MODULES := core linalg optim geom sim homog patterns db design fab
MODULE_OBJS := $(foreach m,$(MODULES),$(BUILD)/obj/$(m).o)
LIB := $(BUILD)/libinflatable.a

TEST_SRCS  := $(sort $(shell find tests -name 'test_*.c' -not -path 'tests/fuzz/*'))
TEST_BINS  := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRCS))
BENCH_SRCS := $(sort $(wildcard bench/bench_*.c))
BENCH_BINS := $(patsubst bench/%.c,$(BUILD)/%,$(BENCH_SRCS))
CLI_SRCS   := $(sort $(wildcard examples/inflatable/*.c))
EXAMPLE_SRCS := $(sort $(wildcard examples/*.c))
EXAMPLE_BINS := $(patsubst examples/%.c,$(BUILD)/examples/%,$(EXAMPLE_SRCS))
FUZZ_SRCS  := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_REPLAY_BINS := $(patsubst tests/fuzz/%.c,$(BUILD)/fuzz-replay/%,$(FUZZ_SRCS))

.PHONY: all test demo install clean builtin-db fuzz
all: $(LIB) $(BUILD)/inflatable $(TEST_BINS) $(BENCH_BINS) $(EXAMPLE_BINS) $(FUZZ_REPLAY_BINS)

# one object per module (each <module>_module.c includes that module's files)
define MODULE_RULE
$(BUILD)/obj/$(1).o: inflatable_impl/$(1)/$(1)_module.c
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CFLAGS_ALL) -MMD -MP -c $$< -o $$@
endef
$(foreach m,$(MODULES),$(eval $(call MODULE_RULE,$(m))))

$(LIB): $(MODULE_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/inflatable: $(CLI_SRCS) $(wildcard examples/inflatable/*.h) $(LIB)
	$(CC) $(CFLAGS_ALL) $(LDFLAGS) $(CLI_SRCS) $(LIB) $(LDLIBS_ALL) -o $@

$(BUILD)/tests/%: tests/%.c tests/harness.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(LDFLAGS) -Iinflatable_impl $< $(LIB) $(LDLIBS_ALL) -o $@

$(BUILD)/bench_%: bench/bench_%.c $(LIB)
	$(CC) $(CFLAGS_ALL) $(LDFLAGS) $< $(LIB) $(LDLIBS_ALL) -o $@

$(BUILD)/examples/%: examples/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(LDFLAGS) $< $(LIB) $(LDLIBS_ALL) -o $@

# fuzz targets: replay drivers (saved corpus, run by make test) ...
$(BUILD)/fuzz-replay/%: tests/fuzz/%.c tests/fuzz/replay_main.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(LDFLAGS) $< tests/fuzz/replay_main.c $(LIB) $(LDLIBS_ALL) -o $@
# ... and libFuzzer builds with clang (make fuzz; run build-fuzz/fuzz_X -max_total_time=600 corpus)
fuzz:
	@mkdir -p build-fuzz
	for f in $(FUZZ_SRCS); do \
	  clang -std=c11 -O1 -g -D_POSIX_C_SOURCE=200809L -I. -fsanitize=fuzzer,address,undefined \
	    $$f inflatable_impl/library.c -lm -lpthread -o build-fuzz/$$(basename $$f .c) || exit 1; \
	done

test: all
	@INFL_BUILD=$(BUILD) tests/run_tests.sh $(BUILD) $(TEST_BINS) $(FUZZ_REPLAY_BINS)

# Regenerates the built-in material databases compiled into the library (DESIGN §1,
# issue 8): each family sampled on its grid, then written as C arrays. The cell
# solves are single-threaded and deterministic, so the files come out byte-identical.
BUILTIN_FAMILIES ?= cosine dash elliptic_holes
builtin-db: $(BUILD)/inflatable
	@mkdir -p $(BUILD)/builtin
	for f in $(BUILTIN_FAMILIES); do \
	  case $$f in cosine) grid=50;; dash) grid=10,9;; elliptic_holes) grid=14,9,6;; *) grid=10;; esac; \
	  $(BUILD)/inflatable database --family $$f --grid $$grid --quiet -o $(BUILD)/builtin/$$f.db || exit 1; \
	  $(BUILD)/inflatable database c-source $(BUILD)/builtin/$$f.db --name $$f -o inflatable_impl/db/db_builtin_$$f.c || exit 1; \
	done

demo: $(BUILD)/inflatable
	$(BUILD)/inflatable demo -o inflatable-demo --force

install: $(LIB)
	install -d $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 inflatable.h $(DESTDIR)$(PREFIX)/include/
	cp -r inflatable_impl $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	printf 'prefix=%s\nincludedir=$${prefix}/include\nlibdir=$${prefix}/lib\n\nName: inflatable\nDescription: design of surface-based inflatables\nVersion: 0.1.0\nCflags: -I$${includedir}\nLibs: -L$${libdir} -linflatable -lm -lpthread\n' '$(PREFIX)' > $(DESTDIR)$(PREFIX)/lib/pkgconfig/inflatable.pc

clean:
	rm -rf $(BUILD)

-include $(MODULE_OBJS:.o=.d)
