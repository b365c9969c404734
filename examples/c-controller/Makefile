# The C controller: the step function (module.c) and an episode host
# (world.c) linked with the C that lrc generates from a rule table.
#
#   make                     # build/c-controller from rules/eastward.lr
#   make run                 # one episode of a 3x3 robot, its trace printed
#   make RULES=../../rules/demos.lr OUT=build-demos
#   make LRC=lrc             # an lrc on PATH instead of cargo run
#
# tests/emit_c.rs builds it with make (both tables) and compares its traces
# with lrc's simulator, so it cannot rot.

RULES ?= ../../rules/eastward.lr
LRC ?= cargo run --quiet --manifest-path ../../Cargo.toml --bin lrc --
OUT ?= build
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2

all: $(OUT)/c-controller

$(OUT):
	mkdir -p $(OUT)

# One command writes both files.
$(OUT)/rules.c: $(RULES) | $(OUT)
	$(LRC) emit $(RULES) --c -o $(OUT)/rules.c
$(OUT)/rules.h: $(OUT)/rules.c

$(OUT)/rules.o: $(OUT)/rules.c $(OUT)/rules.h
	$(CC) $(CFLAGS) -c $(OUT)/rules.c -o $@
$(OUT)/module.o: module.c module.h $(OUT)/rules.h
	$(CC) $(CFLAGS) -I$(OUT) -c module.c -o $@
$(OUT)/world.o: world.c module.h $(OUT)/rules.h
	$(CC) $(CFLAGS) -I$(OUT) -c world.c -o $@

$(OUT)/c-controller: $(OUT)/rules.o $(OUT)/module.o $(OUT)/world.o
	$(CC) $(CFLAGS) $^ -o $@

run: $(OUT)/c-controller
	$(OUT)/c-controller 3 3

clean:
	rm -rf build build-*

.PHONY: all run clean
