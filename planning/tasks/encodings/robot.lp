% The integrated leg-arm hexapod (shared/spec/robot.md): parts, tool states and
% the stability rule.  Numeric limits and durations come from data/robot.json
% as facts (speed_level/2, speed_cap/2, dur/2, ...).
#program base.

limb("left_limb"; "right_limb").
leg_limb("leg_1", "left_limb").  leg_limb("leg_2", "right_limb").
leg_limb(L, L) :- limb(L).
leg("leg_3"; "leg_4"; "leg_5"; "leg_6").

tool_on("clamp", "left_limb").
tool_on("scissors", "right_limb").
tool_on("speculum", "right_limb").
tool_default("clamp", "closed").  tool_default("scissors", "closed").
tool_default("speculum", "retracted").
tool_op("clamp", "open", "open").      tool_op("clamp", "close", "closed").
tool_op("scissors", "open", "open").   tool_op("scissors", "close", "closed").
tool_op("speculum", "extend", "extended"). tool_op("speculum", "retract", "retracted").

gait("3+3"; "2+4"; "1+5").
height("stand"; "hunker").

% With one or both integrated limbs lifted only the wave/crawl gait keeps the
% centre of mass over the support polygon (its plan name stays "1+5").
init_lifted :- init(limb(_, "lifted")).
base_gait(G) :- init(gait(G)), not init_lifted.
base_gait(G) :- init_lifted, preferred_gait(G).

% Fixed limb positions besides the objects of the world.
reach_point("carry"; "ground"; "front").
