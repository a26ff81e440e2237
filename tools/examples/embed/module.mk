# tools/examples/embed: the embedding example (embed_loop.c, a 1 kHz OSC loop
# against MuJoCo), built the way a user builds it: from an installed armctl
# only (the staged install $(BUILD)/stage/ of tools/embedded/module.mk; no
# -I into this tree). tests/embedded/test_embedded_install.py also builds it from a
# fresh `make install PREFIX=...` with this folder's Makefile and runs it.
$(BIN)/embed_loop: tools/examples/embed/embed_loop.c $$(ARMCTL_STAGE_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) $(USER_CFLAGS) -I$(ARMCTL_STAGE)/include $(LDFLAGS) -o $@ $< -L$(ARMCTL_STAGE)/lib -larmctl_ur5 -larmctl -lm $(MUJOCO_LIBS)

ALL_TARGETS += $(BIN)/embed_loop
