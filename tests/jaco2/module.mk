# tests/jaco2: the Jaco2 driver's tests.
#   test_jaco2_proto  cmocka: every packet jaco2d sends, byte for byte against
#                     literal packets (run by make test with the unit tests)
#   test_ksim_fw      cmocka: the simulated firmware's rules (init, refusal,
#                     limits, errors, the 200 ms timeout)
#   test_jaco2_*.py   pytest: conformance on the simulated arm (netns), the kill
#                     test, faults, the init failures, homing, the hand, the sign check
# Other fragments' variables are used lazily (second expansion, recipes).
JACO2_PROTO_TEST := $(BIN)/test_jaco2_proto
KSIM_FW_TEST     := $(BIN)/test_ksim_fw

$(JACO2_PROTO_TEST): tests/jaco2/test_jaco2_proto.c $$(JACO2_PROTO_OBJ) $(wildcard drivers/jaco2/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Idrivers/jaco2 $(LDFLAGS) -o $@ $< $(JACO2_PROTO_OBJ) $(CMOCKA_LIBS) -lm

$(KSIM_FW_TEST): tests/jaco2/test_ksim_fw.c $$(KSIM_FW_OBJ) $(wildcard sim/kinova_sim/*.h)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -Isim/kinova_sim $(LDFLAGS) -o $@ $< $(KSIM_FW_OBJ) $(CMOCKA_LIBS) -lm

UNIT_TESTS  += $(JACO2_PROTO_TEST) $(KSIM_FW_TEST)
PYTEST_DEPS += tests/jaco2/jaco2d-on-sim
