# fsa: quasi-3D Feasible Speeds and Accelerations for off-road vehicles.
#
#   make            core library build/<cfg>/libfsa.a and the tools
#   make test       install missing packages, build, run every test
#   make test SANITIZE=1   the same under AddressSanitizer + UBSan
#   make demo       fsa-analyze and fsa-replay on the bundled scene: a summary and
#                   one picture, build/<cfg>/demo/demo.png
#   make install PREFIX=/usr/local DESTDIR=
#   make lint       cppcheck and clang-tidy over src/, ports/, tools/
#   make fuzz       libFuzzer targets (clang-14, ASan + UBSan), FUZZ_SECONDS each
#   make fuzz-smoke the same, about 10 s each (CI)
#   make coverage   line and branch coverage of src/ from the cmocka suite (gcovr)
#   make bench      fsa-bench (and fsa-bench-small): timing and size figures
#   make bench-toppra TOPPRA_SRC=DIR  fsa against TOPP-RA's C++ backward pass on
#                   fsa-bench's half-plane cases, one process (DIR: a TOPP-RA
#                   source tree, not in this repository; not part of make test)
#   make cross      Cortex-M7 and Cortex-M33 builds of src/: section sizes, worst
#                   stack depths, RAM budgets (a budget FAIL fails the build)
#   make target-test  the closed-form, governor and cap-frame tests, a governor
#                   scene and examples/ on a Cortex-M7 under QEMU (mps2-an500;
#                   single-precision FPU and Cortex-M33 runs too), compared with
#                   the host's run; instructions per update
#   make examples   examples/: a bare-metal-style control loop (host build)
#   make figures    docs/figures/*.png (gnuplot; installs gnuplot-nox)
#   make spy        lcm-spy with the fsa LCM types (builds build/<cfg>/fsa_lcm.jar)
#   make noise-study  the FSA on noisy heightmaps, raw vs conditioned
#                   (docs/results.md "Noisy maps"; NOISE_SEEDS, default 5)
#
# Build products go to build/rel or build/san (SANITIZE=1), so both can
# coexist. The core (src/) is C99 with no heap, no globals, no I/O.

PREFIX  ?= /usr/local
DESTDIR ?=
CC      ?= cc
CXX     ?= c++
SANITIZE ?= 0

WARN     = -Wall -Wextra -Werror -pedantic
CSTD     = -std=c99
CXXSTD   = -std=c++17
OPT      = -O2 -g
# The core alone: -O3 (the governor update about 5 % faster, fsa-bench) and
# no errno from libm (the core never reads errno; sqrt is one instruction).
# Neither changes a result: ISO C99 mode contracts no a*b+c, and -O3
# reassociates no floating point.
CORE_OPT = -O3 -g -fno-math-errno $(CORE_LTO)
# Link-time optimisation of the core on the host (GCC, release build): each
# object carries GCC's IR beside its code (-ffat-lto-objects), so that a
# program linked with GCC inlines across the core's units (the plane build
# into the total's plane loop, the clip into the row sink, ...):
# docs/results.md §10.7 (the bundled drive's governor updates 5.3 % fewer
# x86 instructions, the same outputs bit for bit). The code in the objects
# serves any other linker; scripts/check-core-symbols.sh reads it, and
# make install installs it alone (no IR: a compiler of another version
# could not read it). Opt-in, LTO=1 (make clean first: objects do not
# record their flags): it doubles the release build's time (a clean make
# all tests 50 -> 107 s here), which CI's budget has no room for. Never
# with SANITIZE=1, in make coverage (its own CORE_OPT) or on the targets
# (make cross builds with its own flags).
LTO ?= 0
CC_IS_GCC := $(shell $(CC) --version 2>/dev/null | grep -q 'Free Software Foundation' && echo 1)
ifeq ($(LTO)$(SANITIZE)$(CC_IS_GCC),101)
  CORE_LTO = -flto=auto -ffat-lto-objects
  CORE_AR  = gcc-ar
else
  CORE_LTO =
  CORE_AR  = ar
endif
ifeq ($(SANITIZE),1)
  CFG    = san
  SANFL  = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
else
  CFG    = rel
  SANFL  =
endif
# The build's knobs (include/fsa/config.h), e.g.
#   make FSA_DEFS="-DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128"
# Everything here is built with them, into a directory of their own
# (build/<cfg>-<hash of the flags>: objects of other knobs are never mixed),
# and make install writes them into fsa.pc's Cflags, so that a program built
# against the installed library agrees with it (fsa_governor_init refuses
# one that does not: FSA_E_ABI).
FSA_DEFS ?=
ifeq ($(strip $(FSA_DEFS)),)
  B      = build/$(CFG)
else
  B      = build/$(CFG)-$(shell printf '%s' '$(strip $(FSA_DEFS))' | md5sum | cut -c1-8)
endif
BASE_CPPFLAGS = -Iinclude -Iports/file
CPPFLAGS = $(BASE_CPPFLAGS) $(FSA_DEFS)
CFLAGS   = $(CSTD) $(WARN) $(OPT) $(SANFL)
# The core also gets the warnings of implicit conversions, shadowing and
# functions without a prototype (as the embedded toolchains' MISRA checks).
CORE_WARN = -Wconversion -Wsign-conversion -Wshadow -Wmissing-prototypes
CORE_CFLAGS = $(CSTD) $(WARN) $(CORE_WARN) $(CORE_OPT) $(SANFL)
CORE_HDR = $(wildcard include/fsa/*.h include/fsa/internal/*.h)
CXXFLAGS = $(CXXSTD) $(WARN) $(OPT) $(SANFL)
LDFLAGS  = $(SANFL)
EIGEN_CFLAGS = -I/usr/include/eigen3

CORE_SRC = $(wildcard src/*.c)
CORE_OBJ = $(CORE_SRC:src/%.c=$(B)/src/%.o)
LIB      = $(B)/libfsa.a

FILE_SRC = $(wildcard ports/file/*.c)
FILE_OBJ = $(FILE_SRC:ports/file/%.c=$(B)/ports/file/%.o)
FILE_LIB = $(B)/libfsa_file.a

# The small configuration (64 KiB target: sizeof(fsa_governor) plus the worst
# stack of fsa_governor_update, see make cross): the core compiled again.
# Window FSAs keep 10 vertices (an inner approximation beyond: conservative;
# the governor's totals have about 5), which makes room for the stack; and
# no exact 3-D model (its 8.9 KiB workspace would not fit: governor.h), nor the
# incremental window's node records (5 KiB: every update evaluates every point).
SMALL_DEFS = -DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128 -DFSA_CELL_INT16 -DFSA_GOV_POLY_VERTS=10 -DFSA_PLANE_BOUNDS=0 \
             -DFSA_GOV_EXACT3D=0 -DFSA_GOV_INCREMENTAL=0 -DFSA_TERRAIN_CHANGES=0 -DFSA_GOV_HOLD_ROBUST=0
SMALL_OBJ  = $(CORE_SRC:src/%.c=$(B)/small/src/%.o)
SMALL_LIB  = $(B)/small/libfsa.a

# LCM: message types generated by lcm-gen at build time; the generated C
# is lcm-gen's (not -pedantic clean), compiled with the other warnings.
LCM_TYPES  = $(wildcard ports/lcm/types/*.lcm)
LCMGEN     = $(B)/lcmgen
LCMGEN_SRC = $(LCM_TYPES:ports/lcm/types/%.lcm=$(LCMGEN)/fsa_lcm_%.c)
LCMGEN_OBJ = $(LCMGEN_SRC:.c=.o)
LCM_SRC    = $(wildcard ports/lcm/*.c)
LCM_OBJ    = $(LCM_SRC:ports/lcm/%.c=$(B)/ports/lcm/%.o)
LCM_LIB    = $(B)/libfsa_lcm.a
LCM_CFLAGS = -I$(LCMGEN) -Iports/lcm
LCM_LIBS   = -llcm

# The same types for Python and Java users: lcm-gen --python (decoding
# needs only struct) and --java, compiled into fsa_lcm.jar against Debian's
# liblcm-java (for lcm-spy: make spy; a test decodes a status with both).
LCMPY      = $(B)/lcmpy
LCMJAVA    = $(B)/lcmjava
LCM_JAR    = /usr/share/java/lcm.jar
JCHART_JAR = /usr/share/java/jchart2d.jar
SPY_JAR    = $(B)/fsa_lcm.jar
JAVAC      = javac -nowarn -encoding UTF-8

# SocketCAN port (Linux): the cap frame sender, candump lines, receive helpers.
CAN_SRC  = $(wildcard ports/can/*.c)
CAN_OBJ  = $(CAN_SRC:ports/can/%.c=$(B)/ports/can/%.o)
CAN_LIB  = $(B)/libfsa_can.a

TOOLS    = $(B)/fsa-governor $(B)/fsa-replay $(B)/fsa-scene-log $(B)/fsa-analyze $(B)/fsa-scene $(B)/fsa-bench $(B)/fsa-bench-small
TOOLS   += $(B)/replan-drive
# Rigid-body (ODE) road-bump validation: the simulator, its tool and test.
BUMPSIM_OBJ = $(B)/tools/bumpsim.o
TOOLS   += $(B)/fsa-bumpsim $(B)/fsa-drive
TOOLS   += $(B)/fsa-can-monitor
TEST_C   = $(wildcard tests/test_*.c)
TEST_CXX = $(wildcard tests/test_*.cpp)
TEST_BIN = $(TEST_C:tests/%.c=$(B)/tests/%) $(TEST_CXX:tests/%.cpp=$(B)/tests/%)
TEST_LIBS = -lcmocka -linih -lm

.PHONY: all lib tools tests test demo install install-core deps test-deps lint clean check-core bench bench-toppra cross figures closedloop hil dbc-check spy noise-study \
        fuzz fuzz-smoke fuzz-build coverage examples target-test

all: lib tools

lib: $(LIB)
tools: $(TOOLS)
tests: $(TEST_BIN)

deps:
	@scripts/install-deps.sh
test-deps:
	@scripts/install-deps.sh test

# The planes' reduction and row sink without GCC's straight-line
# vectoriser: its packing of the scalar arithmetic costs more shuffles than
# it saves (the same operations either way, so the same results; bundled
# drive's updates 0.7 % and a point's total FSA 1.1 % fewer x86
# instructions, docs/results.md §10.7).
$(B)/src/planes.o $(B)/small/src/planes.o: CORE_OPT += -fno-tree-slp-vectorize
$(B)/src/%.o: src/%.c $(CORE_HDR) | $(B)/src
	$(CC) $(CPPFLAGS) $(CORE_CFLAGS) -c $< -o $@
$(B)/ports/file/%.o: ports/file/%.c $(CORE_HDR) $(wildcard ports/file/*.h) | $(B)/ports/file
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(B)/small/src/%.o: src/%.c $(CORE_HDR) | $(B)/small/src
	$(CC) $(BASE_CPPFLAGS) $(SMALL_DEFS) $(CORE_CFLAGS) -c $< -o $@
$(B)/src $(B)/ports/file $(B)/tools $(B)/tests $(B)/small/src:
	mkdir -p $@

$(LCMGEN)/.stamp: $(LCM_TYPES)
	mkdir -p $(LCMGEN) && rm -f $(LCMGEN)/*.[ch]
	lcm-gen -c --c-cpath $(LCMGEN) --c-hpath $(LCMGEN) $(LCM_TYPES)
	touch $@
# The generated sources have no recipe of their own (the stamp's writes
# them), so make keeps the times it read before the stamp ran: their
# objects depend on the stamp itself, or a changed .lcm file would leave
# the old objects in libfsa_lcm.a.
$(LCMGEN_SRC): $(LCMGEN)/.stamp
$(LCMPY)/.stamp: $(LCM_TYPES)
	rm -rf $(LCMPY) && mkdir -p $(LCMPY)
	lcm-gen --python --ppath $(LCMPY) $(LCM_TYPES)
	touch $@
$(SPY_JAR): $(LCM_TYPES)
	rm -rf $(LCMJAVA) && mkdir -p $(LCMJAVA)/src $(LCMJAVA)/classes
	lcm-gen --java --jpath $(LCMJAVA)/src $(LCM_TYPES)
	$(JAVAC) -cp $(LCM_JAR) -d $(LCMJAVA)/classes $$(find $(LCMJAVA)/src -name '*.java')
	jar cf $@ -C $(LCMJAVA)/classes .
$(B)/tests/java/DecodeStatus.class: tests/java/DecodeStatus.java $(SPY_JAR) | $(B)/tests
	mkdir -p $(B)/tests/java
	$(JAVAC) -cp $(SPY_JAR):$(LCM_JAR) -d $(B)/tests/java $<
$(LCMGEN)/%.o: $(LCMGEN)/%.c $(LCMGEN)/.stamp
	$(CC) -std=gnu99 -Wall -Wextra -Werror -Wno-unused-parameter $(OPT) $(SANFL) -I$(LCMGEN) -c $< -o $@
$(B)/ports/lcm/%.o: ports/lcm/%.c $(LCMGEN)/.stamp $(CORE_HDR) $(wildcard ports/lcm/*.h ports/file/*.h) | $(B)/ports/lcm
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) $(CFLAGS) -c $< -o $@
$(B)/ports/lcm:
	mkdir -p $@
$(LCM_LIB): $(LCM_OBJ) $(LCMGEN_OBJ)
	rm -f $@; ar rcs $@ $^

$(B)/ports/can/%.o: ports/can/%.c $(CORE_HDR) $(wildcard ports/can/*.h) | $(B)/ports/can
	$(CC) $(CPPFLAGS) -Iports/can $(CFLAGS) -c $< -o $@
$(B)/ports/can $(B)/hil:
	mkdir -p $@
$(CAN_LIB): $(CAN_OBJ)
	rm -f $@; ar rcs $@ $^

$(LIB): $(CORE_OBJ)
	rm -f $@; $(CORE_AR) rcs $@ $^
$(FILE_LIB): $(FILE_OBJ)
	rm -f $@; ar rcs $@ $^
$(SMALL_LIB): $(SMALL_OBJ)
	rm -f $@; $(CORE_AR) rcs $@ $^

$(B)/fsa-analyze: tools/fsa_analyze.c $(FILE_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(FILE_LIB) $(LIB) $(LDFLAGS) -linih -lm -o $@

$(B)/fsa-scene: tools/fsa_scene.c include/fsa/config.h | $(B)/tools
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LDFLAGS) -lm -o $@

# replan-drive: the bundled drive with a planner re-publishing an overlapping
# plan (docs/results.md 10.4; run under callgrind).
$(B)/replan-drive: tools/bench/replan_drive.c tools/drive_replay.h $(LCM_LIB) $(FILE_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) $(CFLAGS) tools/bench/replan_drive.c $(LCM_LIB) \
	    $(FILE_LIB) $(LIB) $(LDFLAGS) $(LCM_LIBS) -linih -lm -o $@

# fsa-bench: the GLPK baseline in its own file; the bundled drive through the
# LCM and file ports (tools/drive_replay.h: the incremental update's figures).
$(B)/fsa-bench: tools/fsa_bench.c tools/bench_glpk.c tools/bench_glpk.h tools/drive_replay.h \
                tools/csv_clip.c tools/csv_clip.h $(LCM_LIB) $(FILE_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) $(CFLAGS) tools/fsa_bench.c tools/bench_glpk.c tools/csv_clip.c $(LCM_LIB) \
	    $(FILE_LIB) $(LIB) $(LDFLAGS) $(LCM_LIBS) -lglpk -linih -lm -o $@

$(B)/fsa-bench-small: tools/fsa_bench.c tools/csv_clip.c tools/csv_clip.h $(FILE_LIB) $(SMALL_LIB) | $(B)/tools
	$(CC) $(BASE_CPPFLAGS) $(SMALL_DEFS) -DFSA_BENCH_SMALL $(CFLAGS) $< tools/csv_clip.c $(FILE_LIB) $(SMALL_LIB) $(LDFLAGS) -linih -lm -o $@

# (with the CAN port: test_lcm_daemon reads the daemon's candump logs)
$(B)/tests/test_lcm_%: tests/test_lcm_%.c tests/support.h $(LCM_LIB) $(CAN_LIB) $(FILE_LIB) $(LIB) | $(B)/tests
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) -Iports/can -Itests $(CFLAGS) $< $(LCM_LIB) $(CAN_LIB) $(FILE_LIB) $(LIB) $(LDFLAGS) $(LCM_LIBS) $(TEST_LIBS) -o $@
$(B)/tests/%: tests/%.c $(wildcard tests/*.h) $(FILE_LIB) $(LIB) | $(B)/tests
	$(CC) $(CPPFLAGS) -Itests $(CFLAGS) $< $(FILE_LIB) $(LIB) $(LDFLAGS) $(TEST_LIBS) -o $@
$(B)/tests/%: tests/%.cpp $(LIB) | $(B)/tests
	$(CXX) $(CPPFLAGS) -Itests $(EIGEN_CFLAGS) $(CXXFLAGS) $< $(LIB) $(LDFLAGS) -lcmocka -lm -o $@

# The LCM tools. fsa-governor and fsa-replay also need the CAN port.
LCM_TOOL_LIBS = $(LCM_LIB) $(CAN_LIB) $(FILE_LIB) $(LIB)
$(B)/fsa-governor: tools/fsa_governor.c $(LCM_TOOL_LIBS) | $(B)/tools
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) -Iports/can $(CFLAGS) $< $(LCM_TOOL_LIBS) $(LDFLAGS) $(LCM_LIBS) -linih -lm -o $@
$(B)/fsa-replay: tools/fsa_replay.c $(LCM_TOOL_LIBS) | $(B)/tools
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) -Iports/can $(CFLAGS) $< $(LCM_TOOL_LIBS) $(LDFLAGS) $(LCM_LIBS) -linih -lm -o $@
$(B)/fsa-scene-log: tools/fsa_scene_log.c $(LCM_LIB) $(FILE_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) $(LCM_CFLAGS) $(CFLAGS) $< $(LCM_LIB) $(FILE_LIB) $(LIB) $(LDFLAGS) $(LCM_LIBS) -linih -lm -o $@

# The CAN tools: the controller stand-in, the HIL test sender, the port's test.
$(B)/fsa-can-monitor: tools/fsa_can_monitor.c $(CAN_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) -Iports/can $(CFLAGS) $< $(CAN_LIB) $(LIB) $(LDFLAGS) -lm -o $@
$(B)/hil/fsa-cap-sender: tests/hil/cap_sender.c $(CAN_LIB) $(LIB) | $(B)/hil
	$(CC) $(CPPFLAGS) -Iports/can $(CFLAGS) $< $(CAN_LIB) $(LIB) $(LDFLAGS) -lm -o $@
$(B)/tests/test_can: tests/test_can.c tests/support.h $(CAN_LIB) $(LIB) $(B)/fsa-can-monitor | $(B)/tests
	$(CC) $(CPPFLAGS) -Iports/can -Itests $(CFLAGS) $< $(CAN_LIB) $(LIB) $(LDFLAGS) $(TEST_LIBS) -o $@

# Hardware-in-loop: SocketCAN on vcan0 (host, or a small VM when the host
# kernel has no CAN): tests/hil/run.sh. Never skips: fails if it cannot run.
hil: $(B)/fsa-can-monitor $(B)/hil/fsa-cap-sender $(B)/fsa-governor $(B)/fsa-replay $(B)/fsa-scene-log $(B)/fsa-drive
	@tests/hil/run.sh $(B)
# ports/can/fsa_cap.dbc checked against the codec with canmatrix (Debian's
# python3-canmatrix, installed by make test-deps).
dbc-check: $(B)/fsa-can-monitor $(B)/hil/fsa-cap-sender
	@scripts/check-dbc.sh $(B)

# Tests that run tools: test_analyze runs fsa-analyze, test_scene fsa-scene and
# fsa-analyze, test_lcm_daemon the daemon, the replay and fsa-scene-log.
$(B)/tests/test_analyze: $(B)/fsa-analyze
$(B)/tests/test_scene: $(B)/fsa-scene $(B)/fsa-analyze
$(B)/tests/test_lcm_daemon: $(B)/fsa-governor $(B)/fsa-replay $(B)/fsa-scene-log
$(B)/tests/test_drive: $(B)/fsa-drive $(B)/fsa-scene $(B)/fsa-governor
# test_lcm_interop: third-party clients (an E2E P01 checker, the Python and
# Java LCM types) against the daemon's and the replay's outputs.
$(B)/tests/test_lcm_interop: $(B)/fsa-governor $(B)/fsa-replay $(LCMPY)/.stamp \
    $(B)/tests/java/DecodeStatus.class tests/check_e2e_p01.py tests/decode_status.py
# test_version runs make install B=$(B) into a scratch DESTDIR (the library as
# built) and compares its fsa.pc, version.h and CHANGELOG.md's newest release.
$(B)/tests/test_version: include/fsa/version.h
# test_install runs tests/install/scenario.h itself (its reference run).
$(B)/tests/test_install: $(wildcard tests/install/*.h)

$(BUMPSIM_OBJ): tools/bumpsim.cpp tools/bumpsim.h | $(B)/tools
	$(CXX) $(CXXFLAGS) -c $< -o $@
# The two FSA models' predictions for the simulator's tip and slide scenes
# (the simulator itself stays independent of the core).
SCENE_MODELS_OBJ = $(B)/tools/scene_models.o
$(SCENE_MODELS_OBJ): tools/scene_models.cpp tools/scene_models.h tools/bumpsim.h $(CORE_HDR) | $(B)/tools
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@
$(B)/fsa-bumpsim: tools/fsa_bumpsim.cpp tools/bumpsim.h tools/scene_models.h $(BUMPSIM_OBJ) $(SCENE_MODELS_OBJ) $(LIB) | $(B)/tools
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) $< $(BUMPSIM_OBJ) $(SCENE_MODELS_OBJ) $(LIB) $(LDFLAGS) -lode -linih -lm -o $@
# The closed loop (issue 16): the simulator's Plant, the governor, the cap
# frame; the link to the governor (in process, or the daemon over LCM with
# its frames over candump or SocketCAN: tools/drive_link.h).
DRIVE_LINK_OBJ = $(B)/tools/drive_link.o
$(DRIVE_LINK_OBJ): tools/drive_link.cpp tools/drive_link.h $(LCMGEN)/.stamp $(CORE_HDR) $(wildcard ports/can/*.h) | $(B)/tools
	$(CXX) $(CPPFLAGS) $(LCM_CFLAGS) -Iports/can $(CXXFLAGS) -c $< -o $@
$(B)/fsa-drive: tools/fsa_drive.cpp tools/bumpsim.h tools/drive_link.h $(BUMPSIM_OBJ) $(DRIVE_LINK_OBJ) $(LCM_LIB) $(CAN_LIB) $(FILE_LIB) $(LIB) | $(B)/tools
	$(CXX) $(CPPFLAGS) -Itools $(CXXFLAGS) $< $(BUMPSIM_OBJ) $(DRIVE_LINK_OBJ) $(LCM_LIB) $(CAN_LIB) $(FILE_LIB) $(LIB) $(LDFLAGS) $(LCM_LIBS) -lode -linih -lm -o $@
# test_bumpsim links the simulator and the models, and runs fsa-scene and fsa-analyze.
$(B)/tests/test_bumpsim: tests/test_bumpsim.cpp tools/bumpsim.h tools/scene_models.h $(BUMPSIM_OBJ) $(SCENE_MODELS_OBJ) $(LIB) $(B)/fsa-scene $(B)/fsa-analyze | $(B)/tests
	$(CXX) $(CPPFLAGS) -Itools $(CXXFLAGS) $< $(BUMPSIM_OBJ) $(SCENE_MODELS_OBJ) $(LIB) $(LDFLAGS) -lcmocka -lode -linih -lm -o $@

# The closed-loop sweep of fsa-drive (issue 16; docs/results.md "Closed loop").
closedloop:
	@FSA_EXTRA_PKGS="gnuplot-nox" scripts/install-deps.sh
	$(MAKE) --no-print-directory $(B)/fsa-drive $(B)/fsa-scene $(B)/fsa-governor
	@scripts/closedloop.sh $(B)

# lcm-spy with the fsa types: Debian's wrapper passes -Xincgc, which
# OpenJDK 17 refuses, so java is started here with the class path (the
# types' jar, lcm.jar, jchart2d.jar). SPY_URL: the LCM URL to watch
# (default LCM's; e.g. udpm://239.255.76.67:7667?ttl=0).
SPY_URL ?=
spy:
	@FSA_EXTRA_PKGS="liblcm-java libjchart2d-java default-jdk-headless default-jre" scripts/install-deps.sh
	$(MAKE) --no-print-directory $(SPY_JAR)
	java -Djava.net.preferIPv4Stack=true -Xmx256m -cp $(SPY_JAR):$(LCM_JAR):$(JCHART_JAR) lcm.spy.Spy \
	    $(if $(SPY_URL),--lcm-url=$(SPY_URL))
# The noisy-map study (docs/results.md "Noisy maps"): tables on stdout,
# docs/figures/noise_study.png.
NOISE_SEEDS ?= 5
noise-study: $(B)/fsa-analyze $(B)/fsa-scene $(B)/fsa-scene-log $(B)/fsa-replay
	@FSA_EXTRA_PKGS="gnuplot-nox" scripts/install-deps.sh
	python3 scripts/noise-study.py $(B) --seeds $(NOISE_SEEDS)

# The paper's figures and the simulation plots (docs/results.md).
figures:
	@FSA_EXTRA_PKGS="gnuplot-nox" scripts/install-deps.sh
	$(MAKE) --no-print-directory $(B)/fsa-analyze $(B)/fsa-scene $(B)/fsa-bumpsim
	@scripts/figures.sh $(B)

# ---- Fuzzing (libFuzzer, tests/fuzz/) ----------------------------------
# Every object built again by clang-14 with ASan + UBSan and libFuzzer's
# coverage into build/fuzz/; one binary per target; seeds in
# tests/fuzz/<target>/ (scripts/fuzz.sh works on a copy in build/fuzz/).
FUZZ_CC      ?= clang-14
FUZZ_SECONDS ?= 60
FZ           = build/fuzz
FUZZ_FL      = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
               -fno-omit-frame-pointer -g -O1
FUZZ_TARGETS = asc csv ini lcm capframe eval governor rows
FUZZ_BIN     = $(FUZZ_TARGETS:%=$(FZ)/fuzz_%)
FUZZ_OBJ     = $(CORE_SRC:src/%.c=$(FZ)/src/%.o) $(FILE_SRC:ports/file/%.c=$(FZ)/ports/file/%.o) \
               $(FZ)/ports/lcm/fsa_lcm_node.o $(FZ)/ports/lcm/fsa_daemon_config.o \
               $(LCM_TYPES:ports/lcm/types/%.lcm=$(FZ)/lcmgen/fsa_lcm_%.o)
$(FZ)/src/%.o: src/%.c $(CORE_HDR)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CPPFLAGS) $(CSTD) $(WARN) $(FUZZ_FL) -c $< -o $@
$(FZ)/ports/file/%.o: ports/file/%.c $(CORE_HDR) $(wildcard ports/file/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CPPFLAGS) $(CSTD) $(WARN) $(FUZZ_FL) -c $< -o $@
$(FZ)/ports/lcm/%.o: ports/lcm/%.c $(LCMGEN)/.stamp $(CORE_HDR) $(wildcard ports/lcm/*.h ports/file/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CPPFLAGS) $(LCM_CFLAGS) $(CSTD) $(WARN) $(FUZZ_FL) -c $< -o $@
$(FZ)/lcmgen/%.o: $(LCMGEN)/%.c $(LCMGEN)/.stamp
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=gnu99 -Wall -Wextra -Werror -Wno-unused-parameter $(FUZZ_FL) -I$(LCMGEN) -c $< -o $@
$(FZ)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_util.h tests/polygon_props.h $(FUZZ_OBJ)
	$(FUZZ_CC) $(CPPFLAGS) $(LCM_CFLAGS) -Itests/fuzz $(CSTD) $(WARN) \
	    $(FUZZ_FL) -fsanitize=fuzzer $< $(FUZZ_OBJ) -llcm -linih -lm -o $@
# Kept between runs (pattern-rule prerequisites only: make would delete them
# as intermediate files after every build, and rebuild them all next time).
.SECONDARY: $(FUZZ_OBJ)
fuzz-build:
	@FSA_EXTRA_PKGS="clang-14 libclang-rt-14-dev" scripts/install-deps.sh
	$(MAKE) --no-print-directory $(FUZZ_BIN)
fuzz: fuzz-build
	@scripts/fuzz.sh $(FZ) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
fuzz-smoke: fuzz-build
	@scripts/fuzz.sh $(FZ) 10 $(FUZZ_TARGETS)

# Coverage of src/ from the cmocka suite (docs/coverage.md).
coverage: test-deps
	@FSA_EXTRA_PKGS="gcovr" scripts/install-deps.sh
	@scripts/coverage.sh

# The core must not reference an allocator or stdio: checked on the objects.
check-core: $(LIB)
	@scripts/check-core-symbols.sh $(LIB)

test: test-deps
	$(MAKE) --no-print-directory all tests examples
	$(MAKE) --no-print-directory check-core
	@scripts/test-all.sh $(B) "$(MAKE)" $(TEST_BIN)

demo: deps
	@FSA_EXTRA_PKGS="gnuplot-nox" scripts/install-deps.sh
	$(MAKE) --no-print-directory all $(LCMPY)/.stamp
	@scripts/demo.sh $(B)

bench: deps
	$(MAKE) --no-print-directory $(B)/fsa-bench $(B)/fsa-bench-small
	$(B)/fsa-bench

# fsa against TOPP-RA (github hungpham2511/toppra, its C++ library under cpp/,
# CMake + Eigen) on the six half-plane cases of fsa-bench's
# constraints_vs_toppra, in one process (tools/bench/toppra_peer.cpp). TOPP-RA
# is not vendored: TOPPRA_SRC is its source tree (the repository's root or
# its cpp/). Its library is built out of tree under $(B)/toppra (Release,
# static, Seidel only: no qpOASES, GLPK, Pinocchio, tests or Python); the
# figures go to $(B)/toppra-peer.json (fsa-bench --toppra-json reads it), then
# instructions per call under callgrind (tools/bench/toppra_callgrind.sh, if
# valgrind is there). Not part of make test or CI.
TOPPRA_SRC ?=
TOPPRA_CPP  = $(if $(wildcard $(TOPPRA_SRC)/cpp/CMakeLists.txt),$(TOPPRA_SRC)/cpp,$(TOPPRA_SRC))
TOPPRA_B    = $(B)/toppra
TOPPRA_REPS ?= 201
TOPPRA_CASES = $(foreach h,3 24,$(foreach n,64 256 1024,$(B)/toppra-cases/toppra-$(n)x$(h).csv))
bench-toppra: deps
	@test -n "$(TOPPRA_SRC)" && test -f "$(TOPPRA_CPP)/src/toppra/algorithm.cpp" || \
	    { echo "make bench-toppra: TOPPRA_SRC=DIR, a TOPP-RA source tree (git clone https://github.com/hungpham2511/toppra)" >&2; exit 2; }
	@FSA_EXTRA_PKGS="cmake libeigen3-dev" scripts/install-deps.sh
	$(MAKE) --no-print-directory $(B)/fsa-bench $(LIB) $(FILE_LIB)
	cmake -S $(TOPPRA_CPP) -B $(TOPPRA_B) -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTS=OFF \
	    -DPYTHON_BINDINGS=OFF -DBUILD_SHARED_LIBS=OFF -DTOPPRA_WARN_ON=OFF >$(TOPPRA_B).cmake.log
	cmake --build $(TOPPRA_B) -j2 >$(TOPPRA_B).build.log
	$(CC) $(CPPFLAGS) -Itools $(CFLAGS) -c tools/csv_clip.c -o $(B)/tools/csv_clip.o
	$(CXX) $(CPPFLAGS) -Itools -isystem $(TOPPRA_CPP)/src -isystem $(TOPPRA_B)/src $(EIGEN_CFLAGS:-I%=-isystem %) \
	    $(CXXFLAGS) -DNDEBUG tools/bench/toppra_peer.cpp $(B)/tools/csv_clip.o $(TOPPRA_B)/src/libtoppra.a \
	    $(FILE_LIB) $(LIB) $(LDFLAGS) -linih -lm -o $(B)/toppra_peer
	mkdir -p $(B)/toppra-cases
	$(B)/fsa-bench --write-cases $(B)/toppra-cases
	$(B)/toppra_peer --reps $(TOPPRA_REPS) --json $(B)/toppra-peer.json $(TOPPRA_CASES)
	@if command -v valgrind >/dev/null; then tools/bench/toppra_callgrind.sh $(B)/toppra_peer $(TOPPRA_CASES); \
	 else echo "bench-toppra: no valgrind, no instruction counts"; fi

# The Cortex-M7 toolchain is needed here only, not by make test.
cross:
	@FSA_EXTRA_PKGS="gcc-arm-none-eabi libnewlib-arm-none-eabi" scripts/install-deps.sh
	@scripts/cross.sh

# examples/: each a program of its own over the core alone (no LCM, no OS);
# scripts/target-test.sh runs them on the host and on the Cortex-M7.
EXAMPLE_SRC = $(wildcard examples/*.c)
EXAMPLE_BIN = $(EXAMPLE_SRC:examples/%.c=$(B)/examples/%)
examples: $(EXAMPLE_BIN)
$(B)/examples/%: examples/%.c $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB) $(LDFLAGS) -lm -o $@

# The core on the target under QEMU (scripts/target-test.sh); its last line
# is "target: N passed, N failed".
target-test: $(LIB)
	@FSA_EXTRA_PKGS="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm" scripts/install-deps.sh
	@scripts/target-test.sh $(B)

lint: deps
	@scripts/lint.sh

# The public headers (include/fsa/internal/ is not installed), the core and
# the ports' libraries with pkg-config files (fsa.pc's Cflags carry
# FSA_DEFS), the ports' headers (and lcm-gen's) in include/fsa/ports, the
# tools in bin/, the LCM types and the CAN DBC in share/fsa/.
# tests/test_install.c stages it and builds outside C and C++ programs.
PORT_HDR  = $(wildcard ports/*/*.h)
PC_SED    = -e 's|@PREFIX@|$(PREFIX)|' -e 's|@FSA_DEFS@|$(strip $(FSA_DEFS))|' \
            -e 's|@VERSION@|$(shell sed -n 's/.*FSA_VERSION_STRING "\(.*\)"/\1/p' include/fsa/version.h)|'
INST      = $(DESTDIR)$(PREFIX)
# install-core: the core alone (public headers, libfsa.a, fsa.pc), for a
# target without the ports.
install-core: $(LIB)
	install -d $(INST)/include/fsa $(INST)/lib/pkgconfig
	install -m 644 include/fsa/*.h $(INST)/include/fsa/
	objcopy --wildcard -R '.gnu.lto_*' -R '.gnu.debuglto_*' $(LIB) $(INST)/lib/libfsa.a
	chmod 644 $(INST)/lib/libfsa.a
	sed $(PC_SED) fsa.pc.in > $(INST)/lib/pkgconfig/fsa.pc
install: install-core all $(FILE_LIB) $(CAN_LIB) $(LCM_LIB)
	install -d $(INST)/include/fsa/ports $(INST)/bin $(INST)/share/fsa/lcm
	install -m 644 $(PORT_HDR) $(LCMGEN)/*.h $(INST)/include/fsa/ports/
	install -m 644 $(FILE_LIB) $(CAN_LIB) $(LCM_LIB) $(INST)/lib/
	install -m 755 $(TOOLS) $(INST)/bin/
	install -m 644 $(LCM_TYPES) $(INST)/share/fsa/lcm/
	install -m 644 ports/can/fsa_cap.dbc $(INST)/share/fsa/
	for p in file can lcm; do sed $(PC_SED) ports/$$p/fsa-$$p.pc.in > $(INST)/lib/pkgconfig/fsa-$$p.pc; done

clean:
	rm -rf build
