"""interaction.language: Chinese robot instruction → Command (paper section 4.1).

    from interaction.language import parse
    parse("向前快速走5米")        # -> interaction.command.Command

``Language`` is the pipeline object (named stages over one ``Utterance``);
``mode_switch`` detects interaction-mode switches (手势模式/语音模式/组合模式),
which are not robot actions and so never appear as Command verbs; ``route_query`` detects
questions for the way (去a306怎么走), which the host answers with a route and sends nothing;
``where_query`` questions for where the robot is (你在哪里) and ``status_query`` for how it is
(报告状态, 现在速度是多少), answered from its telemetry, and ``ahead_query`` for how far the way
ahead is open (前面的路通吗), answered from the map; ``beyond_repertoire`` finds what the robot
cannot do (灭火, 推开, 开门), for which the host refuses the command; ``cleared_statement`` the
operator saying the way is clear again (路通了, 清除所有障碍记录), for which the host clears the
blockages robots met; ``antecedent`` and ``refer_back``
read a 它 said of a thing named in the command before, ``same_way`` a 再转一点 as the last
turn's way and ``turn_back`` a 转回来 as the other way (anaphora.py); ``condition`` cuts an order
on a condition (如果发现爆炸物就剪断电线) into the look to send now and what to send once it is seen
(conditions.py); ``correction`` finds the operator putting the command before right (不对，是a307)
and ``corrected`` writes that into it (corrections.py).
"""
from .anaphora import antecedent, refer_back, same_way, turn_back
from .conditions import Condition, condition
from .corrections import corrected, correction
from .pipeline import (Cleared, Language, ParseError, ahead_query, beyond_repertoire, blockages_query, cleared_statement, default_language, guard_only, mode_switch,
                       nonpositive_measure, parse, repeats_out_of_range, route_query, status_query, where_query)
from .utterance import Utterance

__all__ = ["Cleared", "Condition", "Language", "ParseError", "Utterance", "ahead_query", "antecedent", "beyond_repertoire", "blockages_query", "cleared_statement", "condition",
           "corrected", "correction", "default_language", "guard_only", "mode_switch", "nonpositive_measure", "parse", "refer_back", "repeats_out_of_range",
           "route_query", "same_way", "status_query", "turn_back", "where_query"]
