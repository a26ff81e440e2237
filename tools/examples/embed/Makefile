# Builds embed_loop from an installed armctl only (`make install PREFIX=...`
# in the armctl tree), found through pkg-config:
#   PKG_CONFIG_PATH=PREFIX/lib/pkgconfig make
#   ./embed_loop `pkg-config --variable=modeldir armctl`/ur5.xml
CC      ?= cc
CFLAGS  ?= -O2
ARMCTL_CFLAGS := $(shell pkg-config --cflags armctl)
ARMCTL_LIBS   := $(shell pkg-config --libs armctl)
ifeq ($(ARMCTL_LIBS),)
$(error pkg-config finds no armctl: set PKG_CONFIG_PATH=PREFIX/lib/pkgconfig)
endif

embed_loop: embed_loop.c
	$(CC) -std=c99 -Wall -Wextra -pedantic -Werror $(CFLAGS) $(ARMCTL_CFLAGS) $(LDFLAGS) -o $@ $< \
	  -larmctl_ur5 $(ARMCTL_LIBS) -lmujoco

clean:
	rm -f embed_loop
.PHONY: clean
