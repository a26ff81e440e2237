"""C text of the staged functions (codegen/staged.py): the three shared stage helpers and
the public functions written over them. A mixin of emit.Emitter (same printer, blocks
and contract comments); which function is staged is gen.choose()'s decision.

Every staged function declares its own work array `double w[...]` (stack, caller's
thread: no static state), calls the stages it needs in order, then runs its own
straight-line remainder over w. T, J and dJ of other frames than the EE go through
the frame table (emit.frame_table) and the column loops of ctemplate.
"""

STAGES = ("fk", "inertia", "twist", "coriolis")
STAGE_ARGS = {"fk": "const double *q, double *w", "inertia": "double *w", "twist": "const double *dq, double *w",
              "coriolis": "double *w"}
STAGE_CALL = {"fk": "%s_fk_(q, w);", "inertia": "%s_inertia_(w);", "twist": "%s_twist_(dq, w);",
              "coriolis": "%s_coriolis_(w);"}
STAGE_DOC = {"fk": "world body transforms X, joint axes Z, anchors A and a x z from q",
             "inertia": "world inertia of every body, its composite and F_i = Ic_i S_i from X",
             "twist": "twists before each joint W, body twists VB, axis rates Sdot, bias accelerations AB",
             "coriolis": "the Coriolis parts Y_j, Z_j (world.py) from inertias and twists"}


class StagedEmit:
    def st_end(self, stage):
        """One past the last slot of `stage` (the work array size a function using it needs)."""
        return max(k for k, (s, _) in enumerate(self.m.st.slots) if s == stage) + 1

    def stage_helpers(self):
        """The static stage functions the chosen staged functions use."""
        st, N = self.m.st, self.name
        L = []
        for stage in STAGES:
            if stage not in self.m.stages_used:
                continue
            outs = st.stage_outputs(stage)
            L += ["/* Stage %s: %s (staged.py; w slots %d..%d). */" % (stage, STAGE_DOC[stage], outs[0][0],
                                                                      outs[-1][0]),
                  "static void %s_%s_(%s)" % (N, stage, STAGE_ARGS[stage]), "{"]
            if stage in ("fk", "twist"):
                L.append("    (void)%s;" % STAGE_ARGS[stage].split(",")[0].split("*")[1])
            # group by slot name (X, Z, ... F): a later group may read an earlier one's slots
            bounds = sorted(set(st.start.values()) | {st.size})
            defined = set()
            for a, b in zip(bounds, bounds[1:]):
                grp = [(k, e) for k, e in outs if a <= k < b]
                if not grp:
                    continue
                idx, d = self.block([e for _, e in grp], "    ", defined)
                defined |= set(idx)
                L += d + ["    w[%d] = %s;" % (k, self.pr(e)) for k, e in grp]
            L += ["}", ""]
        return self.void_unused(L)

    def st_calls(self, stages, ind="    "):
        return [ind + STAGE_CALL[s] % self.name for s in stages]

    def st_size(self, stages):
        return max(self.st_end(s) for s in stages)

    def st_simple(self, fname, arr, outs, params, stages):
        L = self.head(fname) + ["{", "    double w[%d];" % self.st_size(stages)]
        L += ["    (void)%s;" % x for x in params]
        L += self.st_calls(stages)
        _, d = self.block(outs, "    ")
        return self.void_unused(L + d + self.assign(arr, outs, "    ") + ["}", ""])

    def _st_off(self, name):
        return self.m.st.start[name]

    def _st_frame(self, ind, tf="Tf"):
        return ["%s%s_frame_T_(w + %d, w + %d, frame, %s);" % (ind, self.name, self._st_off("X"),
                                                               self._st_off("A"), tf)]

    def _st_jac(self, ind, out):
        return ["%s%s_jac_(w + %d, w + %d, p, %s_fnj_[frame], %s);" % (ind, self.name, self._st_off("Z"),
                                                                       self._st_off("A"), self.name, out)]

    @staticmethod
    def _r_from(ind, tf="Tf"):
        return ["%sdouble r[3];" % ind, "%sint i;" % ind, "%sfor (i = 0; i < 3; ++i)" % ind,
                "%s    r[i] = %s[4 * i] * offset[0] + %s[4 * i + 1] * offset[1] + %s[4 * i + 2] * offset[2];"
                % (ind, tf, tf, tf)]

    def _bad(self):
        return ["    if (frame < 0 || frame >= %d)" % len(self.m.frames), "        return -1;"]

    def st_T(self):
        L = self.head("T") + ["{", "    double w[%d];" % self.st_end("fk"), "    (void)q;"] + self._bad()
        L += self.ee_block((), "    ", "", True, False)[:-1] + ["        return 0;", "    }"]
        L += self.st_calls(["fk"]) + self._st_frame("    ", "T") + ["    return 0;", "}", ""]
        return self.void_unused(L)

    def st_J(self):
        L = self.head("J") + ["{", "    double w[%d], Tf[16];" % self.st_end("fk"), "    (void)q;"] + self._bad()
        L += self.ee_block((), "    ", "", False, True)[:-1] + ["        return 0;", "    }"]
        L += self.st_calls(["fk"]) + self._st_frame("    ")
        L += ["    {", "        const double p[3] = {Tf[3], Tf[7], Tf[11]};"] + self._st_jac("        ", "J")
        L += ["    }", "    if (offset) {"] + self._r_from("        ") + ["        %s_shift_(J, r);" % self.name, "    }"]
        return self.void_unused(L + ["    return 0;", "}", ""])

    def st_dJ(self):
        N, n = self.name, self.m.n
        W, VB = self._st_off("W"), self._st_off("VB")
        L = self.head("dJ") + ["{", "    double w[%d], Tf[16], Jt[%d];" % (self.st_end("twist"), 6 * n)] + self._bad()
        L += self.st_calls(["fk", "twist"]) + self._st_frame("    ")
        L += ["    {", "        const double p[3] = {Tf[3], Tf[7], Tf[11]};",
              "        /* the frame point moves with its body (an anchor: with the body before its joint) */",
              "        const double *tw = %s_fjoint_[frame] >= 0 ? w + %d + 6 * %s_fjoint_[frame]" % (N, W, N),
              "                                                 : w + %d + 6 * %s_fbody_[frame];" % (VB, N),
              "        const double pd[3] = {tw[3] + tw[1] * p[2] - tw[2] * p[1], tw[4] + tw[2] * p[0] - tw[0] * p[2],",
              "                              tw[5] + tw[0] * p[1] - tw[1] * p[0]};",
              "        %s_djac_(w + %d, w + %d, w + %d, p, pd, %s_fnj_[frame], dJ);" % (
                  N, self._st_off("Z"), self._st_off("A"), W, N),
              "        if (offset) {"]
        L += self._st_jac("            ", "Jt") + self._r_from("            ")
        L += ["            %s_dshift_(dJ, Jt + %d, dq, r);" % (N, 3 * n), "        }", "    }"]
        return L + ["    return 0;", "}", ""]

    def st_osc(self):
        m, N, n = self.m, self.name, self.m.n
        st = m.st
        d = st.dyn
        L = self.head("osc_terms") + ["{", "    double w[%d];" % st.size, "    (void)q;", "    (void)dq;"] + self._bad()
        L += self.st_calls(["fk", "inertia"])
        Mflat = self.flatten(d.M)
        idx, dd = self.block(Mflat + list(d.g), "    ")
        L += dd
        L += ["    if (M) {"] + self.assign("M", Mflat, "        ") + ["    }"]
        L += ["    if (g) {"] + self.assign("g", d.g, "        ") + ["    }"]
        _, d2 = self.block(d.Cdq, "        ", idx)
        L += ["    if (cdq) {"] + self.st_calls(["twist"], "        ") + d2 + self.assign("cdq", d.Cdq, "        ")
        L += ["    }"]
        fi = m.ee_frame
        R, pt = st.frame(fi)
        z, o = self.zero_one()
        To = [R[0][0], R[0][1], R[0][2], pt[0], R[1][0], R[1][1], R[1][2], pt[1],
              R[2][0], R[2][1], R[2][2], pt[2], z, z, z, o]
        Jo = self.flatten(st.jacobian(fi, pt))
        _, d3 = self.block(To + Jo, "        ", idx)
        L += ["    if ((T || J) && frame == %d) { /* EE, folded */" % fi] + d3
        L += ["        if (T) {"] + self.assign("T", To, "            ") + ["        }"]
        L += ["        if (J) {"] + self.assign("J", Jo, "            ")
        L += ["            if (offset) {"] + self.rvec_of([x for row in R for x in row], "                ")
        L += ["                %s_shift_(J, r);" % N, "            }", "        }", "    } else if (T || J) {",
              "        double Tf[16];"] + self._st_frame("        ")
        L += ["        if (T) {", "            int k;", "            for (k = 0; k < 16; ++k)",
              "                T[k] = Tf[k];", "        }",
              "        if (J) {", "            const double p[3] = {Tf[3], Tf[7], Tf[11]};"]
        L += self._st_jac("            ", "J") + ["            if (offset) {"] + self._r_from("                ")
        L += ["                %s_shift_(J, r);" % N, "            }", "        }", "    }", "    return 0;", "}", ""]
        return self.void_unused(L)
