# fsa: quasi-3D Feasible Speeds and Accelerations for off-road vehicles.
#
#   make            core library build/<cfg>/libfsa.a and the tools
#   make test       install missing packages, build, run every test
#   make test SANITIZE=1   the same under AddressSanitizer + UBSan
#   make demo       fsa-analyze on the bundled scene, with a summary
#   make install PREFIX=/usr/local DESTDIR=
#   make lint       cppcheck and clang-tidy over src/, ports/, tools/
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
ifeq ($(SANITIZE),1)
  CFG    = san
  SANFL  = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
else
  CFG    = rel
  SANFL  =
endif
B        = build/$(CFG)
CPPFLAGS = -Iinclude -Iports/file
CFLAGS   = $(CSTD) $(WARN) $(OPT) $(SANFL)
CXXFLAGS = $(CXXSTD) $(WARN) $(OPT) $(SANFL)
LDFLAGS  = $(SANFL)
EIGEN_CFLAGS = -I/usr/include/eigen3

CORE_SRC = $(wildcard src/*.c)
CORE_OBJ = $(CORE_SRC:src/%.c=$(B)/src/%.o)
LIB      = $(B)/libfsa.a

FILE_SRC = $(wildcard ports/file/*.c)
FILE_OBJ = $(FILE_SRC:ports/file/%.c=$(B)/ports/file/%.o)
FILE_LIB = $(B)/libfsa_file.a

TOOLS    = $(B)/fsa-analyze $(B)/fsa-scene
TEST_C   = $(wildcard tests/test_*.c)
TEST_CXX = $(wildcard tests/test_*.cpp)
TEST_BIN = $(TEST_C:tests/%.c=$(B)/tests/%) $(TEST_CXX:tests/%.cpp=$(B)/tests/%)
TEST_LIBS = -lcmocka -linih -lm

.PHONY: all lib tools tests test demo install deps lint clean check-core

all: lib tools

lib: $(LIB)
tools: $(TOOLS)
tests: $(TEST_BIN)

deps:
	@scripts/install-deps.sh

$(B)/src/%.o: src/%.c $(wildcard include/fsa/*.h) | $(B)/src
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(B)/ports/file/%.o: ports/file/%.c $(wildcard include/fsa/*.h ports/file/*.h) | $(B)/ports/file
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@
$(B)/src $(B)/ports/file $(B)/tools $(B)/tests:
	mkdir -p $@

$(LIB): $(CORE_OBJ)
	rm -f $@; ar rcs $@ $^
$(FILE_LIB): $(FILE_OBJ)
	rm -f $@; ar rcs $@ $^

$(B)/fsa-analyze: tools/fsa_analyze.c $(FILE_LIB) $(LIB) | $(B)/tools
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(FILE_LIB) $(LIB) $(LDFLAGS) -linih -lm -o $@

$(B)/fsa-scene: tools/fsa_scene.c include/fsa/config.h | $(B)/tools
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LDFLAGS) -lm -o $@

$(B)/tests/%: tests/%.c tests/support.h $(FILE_LIB) $(LIB) | $(B)/tests
	$(CC) $(CPPFLAGS) -Itests $(CFLAGS) $< $(FILE_LIB) $(LIB) $(LDFLAGS) $(TEST_LIBS) -o $@
$(B)/tests/%: tests/%.cpp $(LIB) | $(B)/tests
	$(CXX) $(CPPFLAGS) -Itests $(EIGEN_CFLAGS) $(CXXFLAGS) $< $(LIB) $(LDFLAGS) -lcmocka -lm -o $@

# test_analyze runs the tool.
$(B)/tests/test_analyze: $(B)/fsa-analyze

# The core must not reference an allocator or stdio: checked on the objects.
check-core: $(LIB)
	@scripts/check-core-symbols.sh $(LIB)

test: deps
	$(MAKE) --no-print-directory all tests
	$(MAKE) --no-print-directory check-core
	@scripts/run-tests.sh $(B) $(TEST_BIN)

demo: deps
	$(MAKE) --no-print-directory all
	@scripts/demo.sh $(B)

lint: deps
	@scripts/lint.sh

install: $(LIB)
	install -d $(DESTDIR)$(PREFIX)/include/fsa $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/fsa/*.h $(DESTDIR)$(PREFIX)/include/fsa/
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(shell sed -n 's/.*FSA_VERSION_STRING "\(.*\)"/\1/p' include/fsa/version.h)|' \
	    fsa.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/fsa.pc

clean:
	rm -rf build
