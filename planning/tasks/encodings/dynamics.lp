% Fluents over time: holds(F, t).  derive(t) reads the state at t (which
% Command action is next, which gait is wanted, what is blocked); step(t)
% chooses at most one action at t, checks its preconditions against t-1 and
% writes its effects at t.  As in command.lp, places_* and manipulation_* parts
% hold what only Commands about the world or about limbs and tools need.
#program base.

holds(F, 0) :- init(F).

action(do(I)) :- kind(I, _).
action(face(I)) :- face_turn(I, _).
action(set_gait(G)) :- gait(G).
action(body_height(H)) :- goal(_, height(H)).
loco(do(I)) :- kind(I, K), locomotion_kind(K).
loco(face(I)) :- action(face(I)).

speed_val(S) :- level(S).
speed_val(S) :- init(speed(S)).
speed_val(S) :- req_speed(_, S).
between_up(S, S2) :- speed_val(S), level(S2), level(S3), S < S3, S3 < S2.
level_up(S, S2) :- speed_val(S), level(S2), S2 > S, not between_up(S, S2).
between_down(S, S2) :- speed_val(S), level(S2), level(S3), S2 < S3, S3 < S.
level_down(S, S2) :- speed_val(S), level(S2), S2 < S, not between_down(S, S2).

#program places.

rel_obj(O) :- obj(_, O).
rel_obj(O) :- tgt(_, O).
action(approach(O)) :- rel_obj(O).
action(goto(P)) :- goal(_, at(P)).
action(goto(P)) :- pre(_, at(P)).
action(leave(P)) :- goal(_, left(P)).
loco(approach(O)) :- action(approach(O)).
loco(goto(P)) :- action(goto(P)).
loco(leave(P)) :- action(leave(P)).

#program manipulation.

grasp_obj(O) :- grasp(I), obj(I, O).
grasp_obj(O) :- cmd(I, "Take"), obj(I, O).
action(limb_lift(L)) :- limb(L).
action(limb_lower(L)) :- limb(L).
action(tool(T, Op)) :- tool_op(T, Op, _).
action(reach(L, X)) :- limb(L), reach_point(X).
action(reach(L, O)) :- limb(L), rel_obj(O).

% The limbs a Command action works with: the planner lifts no other.
uses_limb(I, L) :- goal(I, limb(L, "lifted")).
uses_limb(I, L) :- goal(I, tool(T, _)), tool_on(T, L).
uses_limb(I, L) :- pre(I, tool(T, _)), tool_on(T, L).
uses_limb(I, L) :- goal(I, reached(L, _)).
uses_limb(I, L) :- pre(I, reached(L, _)).
uses_limb(I, "left_limb") :- goal(I, holding(_)).
uses_limb(I, "left_limb") :- goal(I, placed(_, _)).
uses_limb(I, "right_limb") :- goal(I, cut(_)).

#program derive(t).

lifted_any(t) :- holds(limb(_, "lifted"), t).
refused_any(t) :- holds(refused(_, _), t).

prev_done(0, t) :- cmd(0, _).
prev_done(I, t) :- cmd(I, _), I > 0, done(I - 1, t).
goal_holds(I, F, t) :- goal(I, F), holds(F, t).
goal_holds(I, gait_ok, t) :- goal(I, gait_ok), holds(gait(G), t), wanted(I, G, t).
unmet(I, t) :- goal(I, F), not goal_holds(I, F, t).
active(I, t) :- cmd(I, _), prev_done(I, t), not done(I, t - 1).
done(I, t) :- active(I, t), not unmet(I, t), not is_blocked(I, t).
done(I, t) :- holds(refused(I, _), t).
done(I, t) :- cmd(I, _), prev_done(I, t), refused_any(t).
done(I, t) :- done(I, t - 1), t > 0.
next(I, t) :- active(I, t), not done(I, t).
undone(t) :- cmd(I, _), not done(I, t).
all_done(t) :- not undone(t).
pre_holds(I, F, t) :- pre(I, F), holds(F, t).
is_blocked(I, t) :- blocked(I, _, t).
% what blocks a Command action is judged in the state where its turn comes
starts(I, t) :- prev_done(I, t), t = 0.
starts(I, t) :- prev_done(I, t), t > 0, not prev_done(I, t - 1).

% Any lifted limb forces the stable gait; otherwise the operator's preference.
wanted(I, G, t) :- cmd(I, _), lifted_any(t), lifted_gait(G).
wanted(I, G, t) :- pref_of(I, G), not lifted_any(t).
cur_wanted(G, t) :- next(I, t), wanted(I, G, t).

% Fewer legs down, slower walking (the controller's caps): a speed a Move asks for over the
% cap is refused below; any other speed is cut to the cap, as the robot itself would.
lifted_count(N, t) :- N = #count { L : holds(limb(L, "lifted"), t) }.
stance_cap(C, t) :- lifted_count(N, t), speed_cap(N, C).
asked_speed(I, S, t) :- next(I, t), req_speed(I, S).
asked_speed(I, S, t) :- next(I, t), not req_speed(I, _), holds(speed(S), t).
walk_speed(I, S, t) :- asked_speed(I, S, t), stance_cap(C, t), S <= C.
walk_speed(I, C, t) :- asked_speed(I, S, t), stance_cap(C, t), S > C.
cur_speed(S, t) :- next(I, t), walk_speed(I, S, t).

raw_speed(I, S, t) :- active(I, t), kind(I, set_speed), req_speed(I, S).
raw_speed(I, S2, t) :- active(I, t), cmd(I, "IncreaseSpeed"), not req_speed(I, _),
                       holds(speed(S), t), level_up(S, S2).
raw_speed(I, S2, t) :- active(I, t), cmd(I, "ReduceSpeed"), not req_speed(I, _),
                       holds(speed(S), t), level_down(S, S2).
% the stance caps set_speed as it caps walks: a step up stops at the cap; a speed the operator
% names over the cap is refused (speed_over_stance below)
new_speed(I, S, t) :- raw_speed(I, S, t), stance_cap(C, t), S <= C.
new_speed(I, C, t) :- raw_speed(I, S, t), not req_speed(I, _), stance_cap(C, t), S > C,
                      holds(speed(S0), t), S0 < C.

% What the planner may not fix by itself: it never drops what the clamp holds,
% never lowers a limb the operator did not ask to lower.
blocked(I, at_speed_limit(V, S), t) :- starts(I, t), kind(I, set_speed), cmd(I, V), not req_speed(I, _),
                                       not new_speed(I, _, t), holds(speed(S), t).
blocked(I, speed_over_stance(S, C), t) :- starts(I, t), kind(I, set_speed), req_speed(I, S),
                                          stance_cap(C, t), S > C.
% "increase to" a lower speed (or "reduce to" a higher one) contradicts itself: refused
blocked(I, not_faster(S, S0), t) :- starts(I, t), cmd(I, "IncreaseSpeedTo"), req_speed(I, S),
                                    holds(speed(S0), t), S < S0.
blocked(I, not_slower(S, S0), t) :- starts(I, t), cmd(I, "ReduceSpeedTo"), req_speed(I, S),
                                    holds(speed(S0), t), S > S0.
blocked(I, unstable_gait(G, L), t) :- starts(I, t), gait_cmd(I, G), not lifted_gait(G),
                                      holds(limb(L, "lifted"), t).
blocked(I, speed_over_stance(S, C), t) :- starts(I, t), cmd(I, V), move_verb(V), req_speed(I, S),
                                          stance_cap(C, t), S > C.

#program places_derive(t).

goal_holds(I, left(P), t) :- goal(I, left(P)), not holds(at(P), t).

#program manipulation_derive(t).

reached_any(L, t) :- holds(reached(L, _), t).
four_legs_idle(t) :- holds(limb("left_limb", "lifted"), t), holds(limb("right_limb", "lifted"), t),
                     holds(raised(L), t), not busy_limb(L, t).
busy_limb("left_limb", t) :- holds(holding(_), t).
blocked(I, limb_busy("left_limb", N), t) :- starts(I, t), grasp(I), obj(I, O),
                                            holds(holding(O2), t), O2 != O, object(O2, N).
blocked(I, limb_busy("left_limb", N), t) :- starts(I, t), cmd(I, "Take"), obj(I, O),
                                            holds(holding(O2), t), O2 != O, object(O2, N).
blocked(I, limb_busy("left_limb", N), t) :- starts(I, t), takeback_limb(I, "left_limb"),
                                            holds(holding(O), t), object(O, N).
blocked(I, not_holding(N), t) :- starts(I, t), cmd(I, "PutDown"), obj(I, O), object(O, N),
                                 not holds(holding(O), t), not holds(placed(O, _), t).
% 松开包裹 lets go of what the clamp holds; 打开箱子 names a thing it does not hold (no lid to open)
blocked(I, loosen_not_held(N), t) :- starts(I, t), cmd(I, "Loosen"), obj(I, O), object(O, N),
                                     not holds(holding(O), t).

#program step(t).

{ occurs(A, t) : action(A) } 1.
1 { occurs(refuse(I, R), t) : blocked(I, R, t - 1) } 1 :- next(I, t - 1), blocked(I, _, t - 1).
:- occurs(refuse(_, _), t), occurs(A, t), action(A).
occupied(t) :- occurs(_, t).
% plans are compact: no idle step before an action; nothing after the last goal.
:- occupied(t), t > 1, not occupied(t - 1).
:- occupied(t), all_done(t - 1).
src(t, I) :- occupied(t), next(I, t - 1).
moving(t) :- occurs(A, t), loco(A).

holds(refused(I, R), t) :- occurs(refuse(I, R), t).

% -- the Command action's own primitive
:- occurs(do(I), t), not next(I, t - 1).
:- occurs(do(I), t), pre(I, F), not pre_holds(I, F, t - 1).
:- occurs(do(I), t), blocked(I, _, t - 1).
holds(performed(I), t) :- occurs(do(I), t).
:- occurs(face(I), t), not next(I, t - 1).
:- occurs(face(I), t), holds(faced(I), t - 1).
holds(faced(I), t) :- occurs(face(I), t).

% -- locomotion needs the wanted gait and the speculum in
:- occurs(A, t), loco(A), holds(gait(G), t - 1), not cur_wanted(G, t - 1).
:- moving(t), holds(tool("speculum", "extended"), t - 1).

% -- gait
:- occurs(set_gait(G), t), holds(gait(G), t - 1).
:- occurs(set_gait(G), t), lifted_any(t - 1), not lifted_gait(G).
holds(gait(G), t) :- occurs(set_gait(G), t).
ab(gait(G), t) :- holds(gait(G), t - 1), occurs(set_gait(_), t).

% -- body
:- occurs(body_height(H), t), holds(height(H), t - 1).
holds(height(H), t) :- occurs(body_height(H), t).
ab(height(H), t) :- holds(height(H), t - 1), occurs(body_height(_), t).

% -- speed (v2)
holds(speed(S), t) :- occurs(do(I), t), kind(I, set_speed), new_speed(I, S, t - 1).
ab(speed(S), t) :- holds(speed(S), t - 1), occurs(do(I), t), kind(I, set_speed).

holds(F, t) :- holds(F, t - 1), not ab(F, t).

#program places_step(t).

% -- getting an object within reach of the front limbs (in_reach(L, O): limb L reaches O)
:- occurs(approach(O), t), holds(in_reach(L, O), t - 1) : limb(L).
:- occurs(approach(O), t), holds(holding(O), t - 1).
holds(in_reach(L, O), t) :- occurs(approach(O), t), limb(L).
ab(in_reach(L, O), t) :- holds(in_reach(L, O), t - 1), moving(t).

% -- places
:- occurs(goto(P), t), holds(at(P), t - 1).
% a place is gone to for the action that asks for it, in its turn (not for a later one, midway
% through the one before: 拿起包裹然后去a301 walked to a301 between grasping and lifting the parcel)
:- occurs(goto(P), t), next(I, t - 1), not goal(I, at(P)), not pre(I, at(P)).
:- occurs(leave(P), t), not holds(at(P), t - 1).
% so is a place left (去a306拿起危险品然后离开a306 left a306 before going up to the 危险品, and
% stayed in the room with it)
:- occurs(leave(P), t), next(I, t - 1), not goal(I, left(P)).
% going up to a thing in a room the Command leaves takes the robot into that room (拿起危险品然后
% 离开a306 from the corridor had never been in a306, so there was nothing to leave)
holds(at(P), t) :- occurs(approach(O), t), object_in(O, P), action(leave(P)).
holds(at(P), t) :- occurs(goto(P), t).
ab(at(P), t) :- holds(at(P), t - 1), occurs(goto(P2), t), P2 != P.
ab(at(P), t) :- holds(at(P), t - 1), occurs(leave(P), t).
% leaving a room takes the robot off the spot it stood on in it (离开a306然后回来 came back to
% nowhere: it was still "at" where the Command found it, so the way back was dropped)
ab(at(P), t) :- holds(at(P), t - 1), occurs(leave(_), t), point_place(P).
% a walk takes the robot from where it was: a place reached before it is not where it ends
% (后退一米然后去a301 goes to a301 after the walk, not before it)
ab(at(P), t) :- holds(at(P), t - 1), occurs(do(I), t), kind(I, walk).
% so does going up to an object elsewhere (拿起包裹然后去a301 went to a301 first, then to the
% parcel in a302, and stayed there)
ab(at(P), t) :- holds(at(P), t - 1), occurs(approach(O), t), not object_in(O, P).

#program manipulation_step(t).

% -- limbs: lift only in the stable gait; lower only on request, tools at rest
:- occurs(limb_lift(L), t), not holds(limb(L, "down"), t - 1).
:- occurs(limb_lift(L), t), holds(gait(G), t - 1), not lifted_gait(G).
:- occurs(limb_lift(L), t), next(I, t - 1), not uses_limb(I, L).
:- occurs(limb_lower(L), t), not holds(limb(L, "lifted"), t - 1).
:- occurs(limb_lower(L), t), tool_on(T, L), tool_default(T, S), not holds(tool(T, S), t - 1).
:- occurs(limb_lower("left_limb"), t), holds(holding(_), t - 1).
:- occurs(limb_lower(L), t), next(I, t - 1), not goal(I, limb(L, "down")), not holds(raised(L), t - 1).
:- occurs(limb_lower(L), t), next(I, t - 1), not goal(I, limb(L, "down")), uses_limb(I, L).
% A limb the planner lifted for some work (not one the operator asked up) may go down again
% when that work is done; travel on four legs (slow, and no turning on the move) waits for it.
holds(raised(L), t) :- occurs(limb_lift(L), t), next(I, t - 1), not goal(I, limb(L, "lifted")).
ab(raised(L), t) :- holds(raised(L), t - 1), occurs(limb_lower(L), t).
:- occurs(A, t), loco(A), four_legs_idle(t - 1).
holds(limb(L, "lifted"), t) :- occurs(limb_lift(L), t).
ab(limb(L, "down"), t) :- occurs(limb_lift(L), t).
holds(limb(L, "down"), t) :- occurs(limb_lower(L), t).
ab(limb(L, "lifted"), t) :- occurs(limb_lower(L), t).

% -- tools work on a lifted limb
:- occurs(tool(T, _), t), tool_on(T, L), not holds(limb(L, "lifted"), t - 1).
:- occurs(tool(T, Op), t), tool_op(T, Op, S), holds(tool(T, S), t - 1).
holds(tool(T, S), t) :- occurs(tool(T, Op), t), tool_op(T, Op, S).
ab(tool(T, S), t) :- holds(tool(T, S), t - 1), occurs(tool(T, _), t).

holds(holding(O), t) :- occurs(tool("clamp", "close"), t), holds(reached("left_limb", O), t - 1), grasp_obj(O).
released(O, t) :- occurs(tool("clamp", "open"), t), holds(holding(O), t - 1).
:- released(O, t), next(I, t - 1), not may_release(I, O).
holds(placed(O, X), t) :- released(O, t), holds(reached("left_limb", X), t - 1).
holds(placed(O, "here"), t) :- released(O, t), not reached_any("left_limb", t - 1).
ab(holding(O), t) :- released(O, t).
ab(placed(O, X), t) :- holds(placed(O, X), t - 1), holds(holding(O), t).
holds(cut(O), t) :- occurs(tool("scissors", "close"), t), holds(reached("right_limb", O), t - 1).

% -- placing a lifted limb
:- occurs(reach(L, _), t), not holds(limb(L, "lifted"), t - 1).
:- occurs(reach(L, X), t), holds(reached(L, X), t - 1).
:- occurs(reach(L, O), t), rel_obj(O), not holds(in_reach(L, O), t - 1).
:- occurs(reach("left_limb", O), t), holds(holding(O), t - 1).
% the rod goes out once the limb is in place: moving the arm with it out would bend it
:- occurs(reach("right_limb", _), t), holds(tool("speculum", "extended"), t - 1).
holds(reached(L, X), t) :- occurs(reach(L, X), t).
ab(reached(L, X), t) :- holds(reached(L, X), t - 1), occurs(reach(L, _), t).
ab(reached(L, X), t) :- holds(reached(L, X), t - 1), occurs(limb_lower(L), t).
ab(reached(L, X), t) :- holds(reached(L, X), t - 1), moving(t), X != "carry".
