% What each of the 24 verb types asks for: a primitive to perform (kind/2),
% fluents that must hold when the Command action is done (goal/2), fluents that
% must hold before its primitive (pre/2), and the reasons it cannot be planned
% at all (error/2).  Facts cmd*/N describe the Command; object/2, place/1 ...
% describe the world.
% The rules come in three program parts, one per concern: base (motion, turns,
% speed, waiting, looking), places (objects and places of the world) and
% manipulation (limbs and tools); Python grounds a part only when the Command or
% the state concerns it.
#program base.

v2("Change"; "IncreaseSpeed"; "IncreaseSpeedTo"; "Stop"; "ReduceSpeed"; "ReduceSpeedTo").
move_verb("Move"; "MoveIn"; "MoveBack"; "Leave").

% ---- targets ---------------------------------------------------------------
place_target(I, P) :- cmd_target(I, P, K, _), K != "object".
object_target(I, N) :- cmd_target(I, N, "object", _).
% a place word that names no spot ("室内": where the robot is) means "here".
real_place_target(I, P) :- place_target(I, P), not generic_place(P).

% ---- speed ----------------------------------------------------------------
req_speed(I, S) :- cmd_speed_level(I, L), speed_level(L, S).
req_speed(I, S) :- cmd_speed_mm(I, S).
error(I, speed_over_limit(S, M)) :- req_speed(I, S), speed_max(M), S > M.
error(I, speed_not_positive(S)) :- req_speed(I, S), S <= 0.

% ---- walking (Move, MoveBack, MoveIn, Leave without a place) ---------------
has_dist(I) :- cmd_dist_mm(I, _).
has_dist(I) :- cmd_dist_steps(I, _).
has_dist(I) :- cmd_dist_little(I).
walkish(I) :- cmd(I, V), move_verb(V), not cmd_target(I, _, _, _).

rel_heading("forward", 0). rel_heading("backward", 1800).
rel_heading("left", 900).  rel_heading("right", -900).
heading(I, 1800) :- walkish(I), cmd(I, "MoveBack").
heading(I, 1800) :- walkish(I), cmd(I, "Leave"), not cmd_dir(I, _).
heading(I, H) :- walkish(I), not cmd(I, "MoveBack"), cmd_dir(I, D), rel_heading(D, H).
heading(I, H) :- walkish(I), not cmd(I, "MoveBack"), cmd_dir(I, D), compass(D, H).
heading(I, 0) :- walkish(I), not cmd(I, "MoveBack"), not cmd(I, "Leave"), not cmd_dir(I, _).
error(I, bad_direction(V, D)) :- walkish(I), cmd(I, V), cmd_dir(I, D), not cmd(I, "MoveBack"),
                                 not rel_heading(D, _), not compass(D, _).

dist(I, D) :- walkish(I), cmd_dist_mm(I, D).
dist(I, D * N) :- walkish(I), cmd_dist_steps(I, N), step_mm(D).
dist(I, D) :- walkish(I), cmd_dist_little(I), little_mm(D).
% 向前走三十秒: a walk for a time and no distance goes as far as its speed takes it then
% (plan.lp: the speed when its turn comes)
timed_walk(I, T) :- walkish(I), not has_dist(I), cmd_duration(I, T), T > 0.
dist(I, D) :- walkish(I), not has_dist(I), not timed_walk(I, _), default_move_mm(D).
kind(I, walk) :- walkish(I).

% 右臂往左移一点: a limb or a leg does not walk; walking the whole robot for it would be wrong
error(I, limb_move(V, U)) :- cmd(I, V), move_verb(V), cmd_use(I, U), U != "body", U != "camera".
error(I, missing("target")) :- cmd(I, "MoveIn"), not cmd_target(I, _, _, _), not cmd_dir(I, _), not has_dist(I).
error(I, missing("target")) :- cmd(I, "Move"), not cmd_target(I, _, _, _), not cmd_dir(I, _), not has_dist(I).

% ---- turning ----------------------------------------------------------------
turn_sign("left", 1). turn_sign("counterclockwise", 1).
turn_sign("right", -1). turn_sign("clockwise", -1).
body_turn(I) :- cmd(I, "Turn"), cmd_use(I, "body").
% the whole robot turns, or its body on the legs; a limb, a leg or a tool does not (右臂向左转
% turned the robot); the camera turns with the robot
error(I, bad_use("Turn", U)) :- cmd(I, "Turn"), cmd_use(I, U), U != "body", U != "camera".
turn_mag(I, A) :- cmd(I, "Turn"), cmd_angle(I, A).
turn_mag(I, A) :- cmd(I, "Turn"), not cmd_angle(I, _), body_turn(I), body_rotate_max(A).
turn_mag(I, A) :- cmd(I, "Turn"), not cmd_angle(I, _), not body_turn(I), not cmd_dist_little(I), default_turn(A).
turn_mag(I, A) :- cmd(I, "Turn"), not cmd_angle(I, _), not body_turn(I), cmd_dist_little(I), little_turn(A).   % 左转一点
signed_turn(I, S * A) :- cmd(I, "Turn"), cmd_dir(I, D), turn_sign(D, S), turn_mag(I, A).
signed_turn(I, A) :- cmd(I, "Turn"), not cmd_dir(I, _), turn_mag(I, A).
signed_turn(I, 1800) :- cmd(I, "Turn"), not body_turn(I), cmd_dir(I, "backward").
signed_turn(I, H) :- cmd(I, "Turn"), not body_turn(I), cmd_dir(I, D), compass(D, H).
signed_turn(I, 1800) :- cmd(I, "TurnAround").
error(I, bad_direction("Turn", D)) :- cmd(I, "Turn"), cmd_dir(I, D), not body_turn(I),
    not turn_sign(D, _), not compass(D, _), D != "backward".
error(I, bad_direction("Turn", D)) :- body_turn(I), cmd_dir(I, D), not turn_sign(D, _), D != "forward".
% 身体回正, 机身朝前: the body turned back square on the legs (body_rotate takes the angle to hold)
signed_turn(I, 0) :- body_turn(I), cmd_dir(I, "forward").
error(I, turn_target) :- cmd(I, "Turn"), cmd_target(I, _, _, _).
kind(I, turn) :- cmd(I, ("Turn"; "TurnAround")), not body_turn(I).
kind(I, body_rotate) :- body_turn(I).
error(I, rotate_over_limit(A, M)) :- body_turn(I), signed_turn(I, A), body_rotate_max(M), |A| > M.

% Keep holds the present posture for a while: a wait.
kind(I, wait) :- cmd(I, "Keep").
wait_ms(I, D) :- cmd(I, "Keep"), cmd_duration(I, D).
wait_ms(I, D) :- cmd(I, "Keep"), not cmd_duration(I, _), default_keep(D).

% ---- observation ----------------------------------------------------------------
kind(I, observe) :- cmd(I, "Observe").
% the side the object (or the Command) points at: face it before looking
face_turn(I, H) :- cmd(I, "Observe"), cmd_object_dir(I, D), rel_heading(D, H), H != 0, not went_to_it(I).
% 去检查那个箱子 + PalmLeft: the walk just before went up to the thing and faces it already
went_to_it(I) :- cmd(I, "Observe"), cmd_object(I, N), cmd(I - 1, ("Move"; "MoveIn")), object_target(I - 1, N).
face_turn(I, H) :- cmd(I, "Observe"), cmd_dir(I, D), rel_heading(D, H), H != 0.
face_turn(I, H) :- cmd(I, "Observe"), cmd_dir(I, D), compass(D, H), H != 0.
pre(I, faced(I)) :- face_turn(I, _).
observe_what(I, N) :- cmd(I, "Observe"), cmd_object(I, N).
observe_what(I, "") :- cmd(I, "Observe"), not cmd_object(I, _).

% ---- v2: executed at once ---------------------------------------------------------
kind(I, stop) :- cmd(I, "Stop").
goal(I, gait_ok) :- cmd(I, "Change"), cmd_gait(I, _).
kind(I, set_speed) :- cmd(I, ("IncreaseSpeed"; "ReduceSpeed"; "IncreaseSpeedTo"; "ReduceSpeedTo")).
kind(I, set_speed) :- cmd(I, "Change"), req_speed(I, _).
error(I, missing("gait")) :- cmd(I, "Change"), not cmd_gait(I, _), not req_speed(I, _).
error(I, missing("speed")) :- cmd(I, ("IncreaseSpeedTo"; "ReduceSpeedTo")), not req_speed(I, _).

% The gait the operator prefers while every limb is down: the last Change or
% Move- or Turn-with-gait so far, else the robot's own.
gait_cmd(I, G) :- cmd_gait(I, G), cmd(I, ("Change"; "Move"; "MoveBack"; "MoveIn"; "Leave"; "Turn"; "TurnAround")).
pref_of(I, G) :- cmd(I, _), gait_cmd(J, G), J <= I, not later_gait_cmd(J, I).
later_gait_cmd(J, I) :- gait_cmd(J, _), gait_cmd(K, _), J < K, K <= I, cmd(I, _).
gait_cmd_by(I) :- cmd(I, _), gait_cmd(J, _), J <= I.
pref_of(I, G) :- cmd(I, _), base_gait(G), not gait_cmd_by(I).
last_cmd(N) :- N = #max { I : cmd(I, _) }.

% Command actions with a primitive of their own are done once it is performed.
goal(I, performed(I)) :- kind(I, _).
locomotion_kind(walk; turn).

#program places.

% ---- objects -----------------------------------------------------------------

% Candidates for a named object: the one held, else the world's objects with
% that name, filtered by the place and the side the Command gives, nearest first.
cand(I, O) :- cmd_object(I, N), object(O, N).
bad(I, O) :- cand(I, O), cmd_object_at(I, P), not in_at(I, O, P), not generic_place(P).
% the side as the robot will stand when the action's turn comes (facts.side_views), else as it stands now
bad(I, O) :- cand(I, O), cmd_object_dir(I, D), side(D), not side_seen(I), not object_side(O, D).
bad(I, O) :- cand(I, O), cmd_object_dir(I, D), side(D), side_seen(I), not side_from(I, O, D).
bad(I, O) :- cand(I, O), object_target(I, T), cmd(I, "TakeOut"), not in_at(I, O, T).
% 把所有危险品放进防爆罐: one action for each, held to its thing (facts.each_thing)
bad(I, O) :- cand(I, O), cmd_thing(I, T), O != T.
ok(I, O) :- cand(I, O), not bad(I, O).
% after "go to a306", "pick up the 易燃物" means the one in a306 when there is one there
dest_before(I, P) :- cmd(I, _), goto_target(J, P), J < I, not later_dest(J, I).
later_dest(J, I) :- goto_target(J, _), goto_target(K, _), J < K, K < I, cmd(I, _).
% (nor is a place the robot then leaves for a thing elsewhere: 去a301然后放回原处)
% (by name: which thing it is would make these rules depend on themselves)
later_dest(J, I) :- goto_target(J, P), to_thing(K), J < K, K < I, cmd(I, _), not thing_there(K, P).
to_thing(K) :- cmd(K, ("Move"; "MoveIn"; "MoveBack"; "Take")), object_target(K, _).
thing_there(K, P) :- to_thing(K), object_target(K, N), not origin_word(N), object(T, N), object_in(T, P).
% (nor is a spot: 绕过防爆罐然后拿起危险品, 回到刚才的位置然后拿起包裹 look for the nearest one)
goto_target(J, P) :- cmd(J, ("Move"; "MoveIn"; "MoveBack")), real_place_target(J, P), not carry_leg(J),
                     not point_place(P).
% (a walk that carries a thing there, 把包裹和危险品搬到a301, is no place the next thing is looked for in)
local(I, O) :- ok(I, O), dest_before(I, P), dest_holds(I, P, O).
dest_holds(I, P, O) :- in_at(I, O, P).
dest_holds(I, P, O) :- entrance_of(P, R), in_at(I, O, R).
% Where a thing lies when an action's turn comes: where the world has it, unless the clamp took it
% elsewhere earlier in the Command (把包裹搬到a301然后去a302拿起包裹 finds none in a302 now;
% 把包裹搬到a301然后拿起a301的包裹 finds it there). moved/3 are facts: the moved_to/3 of a first
% ground (the manipulation part), given back by solver.solve until they agree, so that what is
% found where stays stratified (error/2 is read off the grounding).
in_at(I, O, P) :- cand(I, O), object_in(O, P), not moved_before(I, O).
in_at(I, O, P) :- cand(I, O), last_move(I, O, J), moved(J, O, P).
in_at(I, O, Q) :- cand(I, O), last_move(I, O, J), moved(J, O, P), place_within(P, Q).
in_at(I, O, R) :- cand(I, O), last_move(I, O, J), moved(J, O, thing(T)), object_in(T, R).
in_at(I, O, N) :- cand(I, O), last_move(I, O, J), moved(J, O, thing(T)), object(T, N).
% 把包裹搬到a301然后去a302拿起包裹: the 包裹 a302 had is gone, and where to (moved_out/3)
moved_out(I, P, Q) :- cand(I, O), was_in(O, P), last_move(I, O, J), moved(J, O, Q), place(Q), not in_at(I, O, P).
moved_out(I, P, N) :- cand(I, O), was_in(O, P), last_move(I, O, J), moved(J, O, thing(T)), object(T, N),
                      not in_at(I, O, P).
was_in(O, P) :- object_in(O, P).
was_in(O, P) :- entrance_of(P, R), object_in(O, R).
moved_before(I, O) :- cand(I, O), moved(J, O, _), J < I.
last_move(I, O, J) :- cand(I, O), moved(J, O, _), J < I, not later_move(I, O, J).
later_move(I, O, J) :- cand(I, O), moved(J, O, _), moved(K, O, _), J < K, K < I.
has_local(I) :- local(I, _).
pick(I, O) :- local(I, O).
pick(I, O) :- ok(I, O), not has_local(I), not not_at_dest(I, _).
% 去a306拿起可疑包裹 when none lies in a306: say so (it walked to a306 and then on to the one in
% a302); the operator named where the thing is, and only a place said with it (a302的) or no
% place gone to first lets another one do. A thing the clamp holds by then (拿起包裹然后去a301把
% 包裹放进箱子) is no thing to find there.
not_at_dest(I, P) :- dest_before(I, P), not generic_place(P), cmd_object(I, _), needs_object(I),
                     not cmd_object_at(I, _), not obj_held(I), not grabbed_before(I), ok(I, _), not has_local(I).
grabbed_before(I) :- cmd_object(I, N), cmd(J, ("Clamp"; "PickUp"; "TakeOut")), J < I, cmd_object(J, N),
                     not changed_between(J, I).
obj(I, O) :- cmd_object(I, N), held(O, N).
obj(I, O) :- pick(I, O), not obj_held(I), not nearer_pick(I, O), not has_same(I).
nearer_pick(I, O) :- pick(I, O), object_rank(O, R), pick(I, O2), object_rank(O2, R2), (R2, O2) < (R, O).
obj_held(I) :- cmd_object(I, N), held(O, N).
held(O, N) :- init(holding(O)), object(O, N).
side("forward"; "backward"; "left"; "right").

tgt(I, O) :- object_target(I, N), object(O, N), not origin_word(N), not nearer_tgt(I, O).
nearer_tgt(I, O) :- object_target(I, N), object(O, N), object_rank(O, R),
                    object(O2, N), object_rank(O2, R2), (R2, O2) < (R, O).

% Ellipsis that the language stage leaves to the planner: Take/PutDown of the held thing
% (carried_into/2, in the manipulation part: what the clamp holds when the action's turn comes).
obj(I, O) :- cmd(I, "Take"), not cmd_object(I, _), carried_into(I, O).
obj(I, O) :- cmd(I, "PutDown"), not cmd_object(I, _), not cmd_use(I, _), carried_into(I, O).
obj(I, O) :- cmd(I, "PutDown"), not cmd_object(I, _), use_limb(I, "left_limb"), carried_into(I, O).

error(I, object_not_found(N)) :- cmd_object(I, N), needs_object(I), not obj(I, _), not off_side(I),
                                 not misplaced(I), not unknown_at(I, _), not not_at_dest(I, _).
error(I, object_not_at(N, P)) :- cmd_object(I, N), needs_object(I), not_at_dest(I, P), not dest_off_side(I),
                                 not moved_out(I, P, _).
error(I, object_moved(N, P, Q)) :- cmd_object(I, N), needs_object(I), not_at_dest(I, P), not dest_off_side(I),
                                   moved_out(I, P, Q).
% 去a306拿起那个东西 + 1Left when a306's things lie on the robot's right: the side is what is wrong
dest_off_side(I) :- not_at_dest(I, P), cmd_object_dir(I, D), side(D), cand(I, O), dest_holds(I, P, O).
error(I, object_not_on_side(N, D)) :- cmd_object(I, N), needs_object(I), dest_off_side(I), cmd_object_dir(I, D).
% 把右边的箱子拿起来 when the only 箱子 is on the left: say so, not that there is none
off_side(I) :- cmd_object_dir(I, D), side(D), cand(I, O), not out_of_place(I, O), not ok(I, _).
out_of_place(I, O) :- cand(I, O), cmd_object_at(I, P), not in_at(I, O, P), not generic_place(P).
out_of_place(I, O) :- cand(I, O), object_target(I, T), cmd(I, "TakeOut"), not in_at(I, O, T).
error(I, object_not_on_side(N, D)) :- cmd_object(I, N), needs_object(I), not obj(I, _), off_side(I),
                                      cmd_object_dir(I, D).
% 把a305的包裹拿起来, 把桌子上的包裹拿起来 when the 包裹 lie elsewhere: say where they are not
misplaced(I) :- cmd_object_at(I, P), known_at(P), not generic_place(P), cand(I, _), not ok(I, _), not off_side(I).
known_at(P) :- cmd_object_at(_, P), place(P).
known_at(P) :- cmd_object_at(_, P), known_thing(P).
% 把a999的包裹拿起来: the place is what is wrong (unknown_place), not the 包裹; a thing the world
% has (桌子上的包裹) is no unknown place
unknown_at(I, P) :- cmd_object_at(I, P), not known_at(P), not generic_place(P).
error(I, object_not_at(N, P)) :- cmd_object(I, N), needs_object(I), not obj(I, _), misplaced(I),
                                 cmd_object_at(I, P), not moved_out(I, P, _).
error(I, object_moved(N, P, Q)) :- cmd_object(I, N), needs_object(I), not obj(I, _), misplaced(I),
                                   cmd_object_at(I, P), moved_out(I, P, Q).
error(I, object_not_found(N)) :- object_target(I, N), not tgt(I, _), not origin_word(N).
error(I, unknown_place(P)) :- place_target(I, P), not place(P), not generic_place(P).
error(I, unknown_place(P)) :- unknown_at(I, P).

error(I, missing("target")) :- cmd(I, "Take"), not cmd_target(I, _, _, _).
% 去a306把危险品拿出来: with no place said, the object comes out of where it is
error(I, missing("target")) :- cmd(I, "TakeOut"), not cmd_target(I, _, _, _), not cmd_object(I, _).

% ---- going to places and objects --------------------------------------------
% (a MoveBack with a place or an object, 返回出发的地方 / 退回到箱子旁边, goes there like a Move)
goal(I, at(P)) :- cmd(I, ("Move"; "MoveIn"; "MoveBack")), real_place_target(I, P).
goal(I, in_reach(L, O)) :- cmd(I, ("Move"; "MoveIn"; "MoveBack")), tgt(I, O), limb(L).
goal(I, left(P)) :- cmd(I, "Leave"), real_place_target(I, P).
error(I, leave_object) :- cmd(I, "Leave"), object_target(I, _).

pre(I, at(P)) :- cmd(I, "Observe"), real_place_target(I, P).
pre(I, at(P)) :- cmd(I, "Observe"), cmd_object_at(I, P), not generic_place(P), not real_place_target(I, _).
pre(I, in_reach(L, T)) :- cmd(I, "Observe"), tgt(I, T), not cmd_use(I, "speculum"), limb(L).

#program manipulation.

needs_object(I) :- cmd(I, V), V = ("Cut"; "Clamp"; "PickUp"; "Take"; "TakeOut").
% 打开灯: a Loosen of a thing the world does not have (it opened the clamp)
error(I, object_not_found(N)) :- cmd(I, "Loosen"), cmd_object(I, N), not obj(I, _), not off_side(I).
error(I, object_not_on_side(N, D)) :- cmd(I, "Loosen"), cmd_object(I, N), not obj(I, _), off_side(I),
                                      cmd_object_dir(I, D).
error(I, missing("object")) :- needs_object(I), not cmd_object(I, _), not obj(I, _), not tool_only(I, _, _).

% The posture verbs name the tool and no object (Fist: "close the clamp", TwoTogether: "close
% the scissors"): the tool operation itself, on its limb lifted in the stable gait.
tool_only(I, "clamp", "closed") :- cmd(I, "Clamp"), cmd_use(I, "clamp"), not cmd_object(I, _).
tool_only(I, "scissors", "closed") :- cmd(I, "Cut"), cmd_use(I, "scissors"), not cmd_object(I, _).
goal(I, tool(T, S)) :- tool_only(I, T, S).

% What the clamp holds when a Command action's turn comes: what the last grasp before it took,
% unless an action in between may have set it down; else what it held at the start.
hand_change(K) :- grasp(K), not tool_only(K, _, _).
hand_change(K) :- cmd(K, "Take").
hand_change(K) :- cmd(K, "PutDown"), not cmd_use(K, _).
hand_change(K) :- cmd(K, "PutDown"), use_limb(K, "left_limb").
hand_change(K) :- cmd(K, "Loosen"), goal(K, tool("clamp", "open")).
changed_between(J, I) :- hand_change(J), hand_change(K), cmd(I, _), J < K, K < I.
changed_before(I) :- cmd(I, _), hand_change(K), K < I.
carried_into(I, O) :- cmd(I, _), grasp(J), J < I, obj(J, O), not changed_between(J, I).
carried_into(I, O) :- cmd(I, _), init(holding(O)), not changed_before(I).
% 去大厅把包裹送到a301 (PickUp, Move, PutDown), 拿起包裹然后去a301把包裹放进箱子: a thing named that the
% clamp has taken by then is the one it took, not the nearest of that name nor one where it went
% (names_same/2: the same name, one in the other, or 东西; facts.command_facts)
same_thing(I, J) :- cmd_object(I, N), grasp(J), J < I, cmd_object(J, M), names_same(N, M),
                    not changed_between(J, I), not grasp(I).
has_same(I) :- same_thing(I, _).
obj(I, O) :- same_thing(I, J), obj(J, O).

% ---- the body and the limbs ---------------------------------------------------
% A tool stands for the limb that carries it; leg_1/leg_2 are the integrated limbs.
use_limb(I, L) :- cmd_use(I, U), leg_limb(U, L).
use_limb(I, L) :- cmd_use(I, T), tool_on(T, L).
error(I, leg_not_liftable(U)) :- cmd(I, ("PutUp"; "PutDown"; "Stretch"; "TakeBack"; "Keep")), cmd_use(I, U), leg(U).

goal(I, height("stand")) :- cmd(I, "PutUp"), cmd_use(I, "body").
goal(I, height("hunker")) :- cmd(I, "PutDown"), cmd_use(I, "body").
goal(I, limb(L, "lifted")) :- cmd(I, "PutUp"), use_limb(I, L).
goal(I, limb("left_limb", "lifted")) :- cmd(I, "PutUp"), not cmd_use(I, _), init(holding(_)).
error(I, missing("use")) :- cmd(I, "PutUp"), not cmd_use(I, _), not init(holding(_)).

% PutDown lowers a limb and so restores the gait; what the clamp holds is set down first.
putdown_limb(I, L) :- cmd(I, "PutDown"), use_limb(I, L).
putdown_limb(I, "left_limb") :- cmd(I, "PutDown"), not cmd_use(I, _), obj(I, _).
putdown_limb(I, "left_limb") :- cmd(I, "PutDown"), not cmd_use(I, _), init(holding(_)).
putdown_limb(I, L) :- cmd(I, "PutDown"), not cmd_use(I, _), not init(holding(_)), not obj(I, _), init(limb(L, "lifted")).
putdown_any(I) :- cmd(I, "PutDown"), not cmd_use(I, _), not init(holding(_)), not obj(I, _), not init_lifted.
goal(I, limb(L, "down")) :- putdown_limb(I, L).
goal(I, gait_ok) :- putdown_limb(I, _).
goal(I, limb(L, "down")) :- putdown_any(I), limb(L).
goal(I, gait_ok) :- putdown_any(I).
goal(I, placed(O, "ground")) :- cmd(I, "PutDown"), obj(I, O).
may_release(I, O) :- cmd(I, "PutDown"), obj(I, O).
may_release(I, O) :- putdown_limb(I, "left_limb"), init(holding(O)).

% TakeBack restores a limb (its tools to their rest state, the limb down, the gait back).
takeback_limb(I, L) :- cmd(I, "TakeBack"), use_limb(I, L).
takeback_limb(I, L) :- cmd(I, "TakeBack"), not cmd_use(I, _), limb(L).
goal(I, limb(L, "down")) :- takeback_limb(I, L), not cmd_use(I, "speculum").
goal(I, tool(T, S)) :- takeback_limb(I, L), tool_on(T, L), tool_default(T, S).
goal(I, gait_ok) :- takeback_limb(I, _).
goal(I, limb("right_limb", "down")) :- cmd(I, "TakeBack"), cmd_use(I, "speculum").
error(I, limb_busy("left_limb", N)) :- takeback_limb(I, "left_limb"), init(holding(O)), object(O, N).

goal(I, tool(T, "open")) :- cmd(I, "Loosen"), cmd_use(I, T), T = ("clamp"; "scissors").
goal(I, tool("clamp", "open")) :- cmd(I, "Loosen"), cmd_use(I, "left_limb").
goal(I, tool("scissors", "open")) :- cmd(I, "Loosen"), cmd_use(I, "right_limb").
goal(I, tool("clamp", "open")) :- cmd(I, "Loosen"), not cmd_use(I, _).
may_release(I, O) :- cmd(I, "Loosen"), goal(I, tool("clamp", "open")), init(holding(O)).
may_release(I, O) :- cmd(I, "Loosen"), goal(I, tool("clamp", "open")), object(O, _).
error(I, bad_use(V, U)) :- cmd(I, V), V = "Loosen", cmd_use(I, U), not goal(I, tool(_, "open")).

% Grasping is the clamp's job (left limb); cutting is the scissors' (right limb).
grasp(I) :- cmd(I, ("Clamp"; "PickUp"; "TakeOut")).
% 拿起桌子, 把箱子搬到a302: furniture (what the world has as an obstacle) is too big to lift or
% carry; 夹住 still holds it where it stands
error(I, too_big(N)) :- cmd(I, ("PickUp"; "TakeOut"; "Take")), cmd_object(I, N), obj(I, O), obstacle(O).
% 拿起火焰, 剪断火焰, 夹住门缝: what the world has only to be looked at (look_only/1: a fire, a gap)
% is no thing for the clamp or the scissors; the robot looks at it, goes up to it or away from it
error(I, not_handled(V, N)) :- cmd(I, V), V = ("PickUp"; "TakeOut"; "Take"; "Clamp"; "Cut"), cmd_object(I, N),
                               obj(I, O), look_only(O).
% 放到桌子上: a top higher than the clamp gets (top_cm/2, reach_top_cm/1) is no place to set a thing
% down (it was let go beside the table, on the floor); 放到桌子旁边 is
error(I, too_high(N, H, R)) :- cmd(I, "Take"), cmd_target(I, N, "object", "on"), tgt(I, T), top_cm(T, H),
                               reach_top_cm(R), H > R.
goal(I, holding(O)) :- grasp(I), obj(I, O).
goal(I, reached("left_limb", "carry")) :- cmd(I, ("PickUp"; "TakeOut")), obj(I, O), not held(O, _).
error(I, bad_use(V, U)) :- grasp(I), cmd(I, V), cmd_use(I, U), not use_limb(I, "left_limb").
error(I, bad_use(V, U)) :- cmd(I, V), V = "Take", cmd_use(I, U), not use_limb(I, "left_limb").
goal(I, cut(O)) :- cmd(I, "Cut"), obj(I, O).
error(I, bad_use("Cut", U)) :- cmd(I, "Cut"), cmd_use(I, U), U != "scissors", U != "right_limb", U != "leg_2".
goal(I, placed(O, T)) :- cmd(I, "Take"), obj(I, O), tgt(I, T).
% 拿起危险品然后放回原处: back on the spot it was taken from (home_of/2: facts.world_facts), which
% only a thing the clamp holds by then has; the held one's is where the robot took it
tgt(I, H) :- object_target(I, N), origin_word(N), cmd(I, "Take"), obj(I, O), carried_into(I, O), home_of(O, H).
error(I, put_back_not_held(M)) :- object_target(I, N), origin_word(N), cmd(I, "Take"), obj(I, O), object(O, M),
                                  not carried_into(I, O).
error(I, no_origin(M)) :- object_target(I, N), origin_word(N), cmd(I, "Take"), obj(I, O), object(O, M),
                          carried_into(I, O), not home_of(O, _).
may_release(I, O) :- cmd(I, "Take"), obj(I, O).

% ---- things moved within the Command ------------------------------------------
% A thing the clamp lets go of lies, for the actions after, where the robot took it (in_at/3): in
% the container a Take puts it in, or in the place the last walk with it in the clamp went to
% (place_within/2: the floor and the building of that place too). Set down where it was taken
% up, it stays where the world has it; 放回原处 puts it back there.
let_go(J, O) :- may_release(J, O), carried_into(J, O).
held_since(J, O, K) :- let_go(J, O), grasp(K), K < J, obj(K, O), not changed_between(K, J).
held_since(J, O, -1) :- let_go(J, O), init(holding(O)), not changed_before(J).
relocates(M, P) :- cmd(M, ("Move"; "MoveIn"; "MoveBack"; "Observe")), real_place_target(M, P).
relocates(M, R) :- cmd(M, ("Move"; "MoveIn"; "MoveBack")), tgt(M, T), object_in(T, R), place(R).
went_with(J, O, M) :- held_since(J, O, K), relocates(M, _), K < M, M < J.
later_went(J, O, M) :- went_with(J, O, M), went_with(J, O, M2), M < M2.
put_away(J, O) :- cmd(J, "Take"), obj(J, O), tgt(J, _).
put_in(J, O, T) :- cmd(J, "Take"), obj(J, O), tgt(J, T), T != O, not home_of(O, T).
moved_to(J, O, P) :- went_with(J, O, M), not later_went(J, O, M), relocates(M, P), not put_away(J, O).
moved_to(J, O, thing(T)) :- put_in(J, O, T).
moved_to(J, O, P) :- cmd(J, "Take"), obj(J, O), tgt(J, H), home_of(O, H), object_in(O, P).

% Stretch: the speculum (default) or a limb reaches out, into the target when given.
stretch_speculum(I) :- cmd(I, "Stretch"), cmd_use(I, "speculum").
stretch_speculum(I) :- cmd(I, "Stretch"), not cmd_use(I, _).
goal(I, tool("speculum", "extended")) :- stretch_speculum(I).
goal(I, reached("right_limb", T)) :- stretch_speculum(I), tgt(I, T).
goal(I, reached("right_limb", "front")) :- stretch_speculum(I), not cmd_target(I, _, _, _).
goal(I, reached(L, T)) :- cmd(I, "Stretch"), not stretch_speculum(I), use_limb(I, L), tgt(I, T).
goal(I, reached(L, "front")) :- cmd(I, "Stretch"), not stretch_speculum(I), use_limb(I, L), not cmd_target(I, _, _, _),
                                 not cmd_nudge(I, _).
% 右臂往左移一点: the tool tip moved from where it is (facts.limb_nudges: a reach point of its own)
goal(I, reached(L, N)) :- cmd(I, "Stretch"), use_limb(I, L), cmd_nudge(I, N).
error(I, bad_use("Stretch", U)) :- cmd(I, "Stretch"), cmd_use(I, U), not use_limb(I, _), not leg(U).
error(I, stretch_place(P)) :- cmd(I, "Stretch"), real_place_target(I, P).

pre(I, reached("right_limb", T)) :- cmd(I, "Observe"), tgt(I, T), cmd_use(I, "speculum").
% 用窥镜检查门缝: the rod goes into the thing it looks at, so the robot goes up to it first
pre(I, reached("right_limb", O)) :- cmd(I, "Observe"), cmd_use(I, "speculum"), obj(I, O), not tgt(I, _).
pre(I, tool("speculum", "extended")) :- cmd(I, "Observe"), cmd_use(I, "speculum").
