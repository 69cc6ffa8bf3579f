% The plan read back by Python: act(T, Primitive, Source), the goal test, and
% the optimisation (fewest actions first, then least estimated time).
#program base.
#show act/3.
#show error/2.

#program step(t).

act(t, walk(H, D, S, G), I) :- occurs(do(I), t), kind(I, walk), heading(I, H), dist(I, D),
                               cur_speed(S, t - 1), holds(gait(G), t - 1).
act(t, walk(H, S * T / 1000, S, G), I) :- occurs(do(I), t), kind(I, walk), heading(I, H), timed_walk(I, T),
                                           cur_speed(S, t - 1), holds(gait(G), t - 1).
act(t, turn(A, G), I) :- occurs(do(I), t), kind(I, turn), signed_turn(I, A), holds(gait(G), t - 1).
act(t, turn(H, G), I) :- occurs(face(I), t), face_turn(I, H), holds(gait(G), t - 1).
act(t, body_rotate(A), I) :- occurs(do(I), t), kind(I, body_rotate), signed_turn(I, A).
act(t, wait(D), I) :- occurs(do(I), t), kind(I, wait), wait_ms(I, D).
act(t, observe(N), I) :- occurs(do(I), t), kind(I, observe), observe_what(I, N).
act(t, stop, I) :- occurs(do(I), t), kind(I, stop).
act(t, set_speed(S), I) :- occurs(do(I), t), kind(I, set_speed), new_speed(I, S, t - 1).
act(t, set_gait(G), I) :- occurs(set_gait(G), t), src(t, I).
act(t, body_height(H), I) :- occurs(body_height(H), t), src(t, I).
act(t, refuse(R), I) :- occurs(refuse(I, R), t).

% Estimated time in ms.
cost(t, D * 1000 / S) :- act(t, walk(_, D, S, _), _), S > 0.
cost(t, |A| * 100 / R) :- act(t, turn(A, G), _), turn_rate(G, R).
cost(t, |A| * 100 / R) :- act(t, body_rotate(A), _), body_rotate_rate(R).
cost(t, D) :- act(t, wait(D), _).
cost(t, C) :- act(t, observe(_), _), dur(observe, C).
cost(t, C) :- act(t, set_gait(_), _), dur(set_gait, C).
cost(t, C) :- act(t, body_height(_), _), dur(body_height, C).

#minimize { 1@2, t : occupied(t) }.
#minimize { C@1, t : cost(t, C) }.
% among plans equally short and fast, travel with the limbs down
#minimize { 1@0, t : moving(t), lifted_any(t - 1) }.

#program places_step(t).

act(t, approach(O, S, G), I) :- occurs(approach(O), t), src(t, I), cur_speed(S, t - 1), holds(gait(G), t - 1).
act(t, goto(P, S, G), I) :- occurs(goto(P), t), src(t, I), cur_speed(S, t - 1), holds(gait(G), t - 1).
act(t, leave(P, S, G), I) :- occurs(leave(P), t), src(t, I), cur_speed(S, t - 1), holds(gait(G), t - 1).
cost(t, D * 1000 / S) :- act(t, approach(O, S, _), _), approach_dist(O, D), S > 0.
cost(t, D * 1000 / S) :- act(t, goto(P, S, _), _), route_len(P, D), S > 0.
cost(t, D * 1000 / S) :- act(t, leave(P, S, _), _), leave_len(P, D), S > 0.

#program manipulation_step(t).

act(t, limb_lift(L), I) :- occurs(limb_lift(L), t), src(t, I).
act(t, limb_lower(L), I) :- occurs(limb_lower(L), t), src(t, I).
act(t, tool(T, Op), I) :- occurs(tool(T, Op), t), src(t, I).
act(t, reach(L, X), I) :- occurs(reach(L, X), t), src(t, I).
cost(t, C) :- act(t, limb_lift(_), _), dur(limb_lift, C).
cost(t, C) :- act(t, limb_lower(_), _), dur(limb_lower, C).
cost(t, C) :- act(t, tool(_, _), _), dur(tool, C).
cost(t, C) :- act(t, reach(_, _), _), dur(limb_reach, C).

#program check(t).
#external query(t).
:- query(t), not all_done(t).

