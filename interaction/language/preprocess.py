"""Stage 1: normalisation, stop-word removal, jieba segmentation and POS tagging.

jieba runs with the language lexicon and the world's places loaded as a user
dictionary, on a private tokenizer so other users of jieba are not affected.
"""
from __future__ import annotations

import logging
import re
import threading
import unicodedata
from typing import Optional

from .lexicon import Lexicon
from .numbers import collapse_ranges, find_quantities
from .utterance import Utterance

_PUNCT_MAP = str.maketrans({"。": ",", "，": ",", "！": ",", "？": ",", "；": ",", "、": ",",
                            "!": ",", "?": ",", ";": ",", "…": ",", "～": ",", "~": ","})
HAN = re.compile(r"[\u3400-\u9fff]")
# a三零六, 五零二房间: ASR spells room digits out.
_CN_DIGITS = {c: str(i) for i, c in enumerate("零一二三四五六七八九")}
_CN_DIGITS["〇"] = "0"
ROOM_LETTER_DIGITS = re.compile(r"(?<![a-z])([a-z]) ?([零〇一二三四五六七八九]{3,4})(?![十百千万点])")
# a3o6, a3O6: a typed room code with the letter o for a zero
ROOM_LETTER_O = re.compile(r"(?<![a-z])([a-z])(?=[0-9o]{3}(?![0-9a-z]))([0-9]*o[0-9o]*)")
ROOM_DIGITS_WORD = re.compile(r"([零〇一二三四五六七八九]{3,4})(号房间|号房|号室|房间|室)")


def _digits(cn: str) -> str:
    return "".join(_CN_DIGITS[c] for c in cn)


# 去306, 进入三零六, 检查502: a bare number right after going in or looking, with nothing after it,
# is the room whose code has those digits, when one room does (a number needs a room word after it
# elsewhere: 306房间)
ROOM_AFTER_VERB = re.compile(r"(去|(?<![直来])到|进入|(?<![前后推])进|前往|走到|走进|检查|搜索|查看|巡查)([零〇一二三四五六七八九]{3,4}|\d{3,4})"
                             r"(?=$|,|然后|再|接着|看看|检查|门口|里面|里)")


# 左转九十, 右转45: a turn by a number with no unit turns that many degrees (it was a place named 九十)
# 向左转四十五度角: the angle (a thing named 角 was turned to)
DEGREE_ANGLE = re.compile(r"(?<=[\d一二三四五六七八九十百])度(?:的)?(?:角|夹角)(?![落度])")
TURN_NUMBER = re.compile(r"((?:[左右]|顺时针|逆时针)(?:转|拐|旋转)|向[左右](?:转|拐)|旋转)"
                         r"(\d{1,3}(?:\.\d+)?|[一二三四五六七八九十百]{1,5})(?=$|,|然后|再|接着|之后|以后)")

# 前进五, 后退两, 往左走三: a walk by a number with no unit walks that many metres (it walked to a
# thing named 五); at most two digits (前进306 is no distance); not a limb's or the body's move
# (左臂往左移五: no metres)
WALK_NUMBER = re.compile(r"(?<![臂手腿肢钳子刀镜身])(前进|后退|倒退|后撤|(?:向|往|朝)(?:前|后|左|右)(?:走|退|移动|移|挪))"
                         r"(\d{1,2}(?:\.\d+)?|[一二两三四五六七八九十]{1,3}(?:点[零一二三四五六七八九]+)?)"
                         r"(?=$|,|然后|再|接着|之后|以后)")


def _room_after_verb(m: re.Match) -> str:
    digits = m.group(2) if m.group(2).isdigit() else _digits(m.group(2))
    from .lexicon import room_codes

    code = room_codes().get(digits)
    return m.group(1) + code if code else m.group(0)


# 向前走五米吧谢谢, 左转好吗: a courtesy after the order is no talk that cancels it.
POLITE_TAIL = re.compile(r"[ ,]*(?:谢谢(?:你|您|啦|了)?|好吗|好不好|行吗|行不行|可以吗|拜托了|辛苦了)[ ,]*$")
# 那个 你往右转: a leading 那个/这个, a pause, then the addressee or a request word is a hesitation,
# not a demonstrative (这个 箱子 拿起来 keeps its 这个).
HESITATION = re.compile(r"^(?:(?:嗯+|呃+|额+|啊+)[ ,]*|(?:那个|这个)[ ,]+(?=你|您|请|帮|麻烦|就|先|嗯|呃|那个|这个|咱|机器人))+")

# 回到原地, 返回原处: back to where the robot was, 原来的位置 (a place); elsewhere 原地 is "on the
# spot" (原地转一圈, 原地待命), a stop word.
RETURN_TO_SPOT = re.compile(r"((?:回到|返回到|返回|(?<![放拿送搬挪摆装扔推移塞挂])回|退回到|退回|走回到|走回|退到)(?:了)?)(?:原地|原处|原位)")

# 原路返回, 沿原路回去: back the way it came, to where the last command set out from (刚才的位置;
# it walked 1 m back, or looked for a thing named 原路)
SAME_WAY_BACK = re.compile(r"(?:沿着?|按照?|顺着|从|走)?原路(?:再)?(?:返回|回去|回来|退回去|退回|走回去|走回|撤回|撤离|折返|返程)")

# 放回去, 把包裹放回原来的地方, 送回原地: put back where the thing was taken from, the place word
# 原处 (the planner knows where); 回到原来的地方 is the robot going back (RETURN_TO_SPOT)
PUT_BACK = re.compile(r"(?:[放搁摆送搬挪]|拿(?!回去))回(?:到)?(?:它们?)?"
                      r"(?:原来的(?:地方|位置)|原来那个?(?:地方|位置|里|儿)|原地|原处|原位|去)(?=$|,|然后|再|吧|接着|之后)")

# 关上夹钳, 把剪刀关闭: close the tool (合上); elsewhere 关闭 turns a thing off
CLOSE_TOOL = re.compile(r"(?:关上|关闭|关紧)(?=夹钳|夹子|钳子|剪刀|剪子)|(?<=夹钳|夹子|钳子|剪刀|剪子)(?:关上|关闭|关紧)")

# 沿着走廊走到头 / 走到底: to the end (尽头) of the way; elsewhere 到头 and 到底 are other words
# (摄像头, 你到底在哪).
TO_THE_END = re.compile(r"(?<=[走跑挪移动爬退])到(?:头|底)(?!部|发)")

# 回家, 返回家里: home is where the robot started (起点); jieba keeps 回家 as one noun
HOME = re.compile(r"(?:返回|回到|回)(?:到)?家(?:里|去)?(?![具人乡属])")

# 拍一张照片, 录一段前面的视频: the count of pictures is no distance (一段) and no object (一张)
PICTURE_COUNT = re.compile(r"[一两几]?(?:张|段|个|组|些)(?=(?:[^,]{0,8}的)?(?:照片|相片|视频|录像|画面|图像|影像))")

# 找到被困人员后停下, 去a306找到包裹: to find is to look for (找到 is no Move to a thing)
FIND = re.compile(r"(?<![没])找到(?!了|过|没)")
# 抬头看看, 低头看一下: the camera looks with the body; the head is no part to lift or lower
HEAD_LOOK = re.compile(r"(?:抬头|低头|仰头|抬起头|低下头)(?:来)?(?=看|瞧|观察|查看|检查|望)")

# 复位, 恢复初始姿态: the robot's own resting pose, said as its parts (each one already so is
# nothing to do): the speculum in, both limbs down, the body up (收回窥镜,放下双臂,站起来)
RESET = re.compile(r"(?:(?<=^)|(?<=,)|(?<=然后)|(?<=再))(?:全部|全身|整体)?"
                   r"(?:复位|归位|初始化|重置|恢复(?:到)?(?:初始|原始|默认|正常|站立|原来)的?(?:姿态|姿势|状态|样子)?|"
                   r"恢复(?:姿态|姿势|原状)|回到初始(?:的)?(?:姿态|姿势|状态))(?:一下)?(?=$|,|然后|再)")

# 沿着走廊一直走, 顺着过道往前走: along the way with nowhere said and no distance goes to its end
# ahead, as 沿着走廊走到头 (a distance or a place after it keeps them: 沿着走廊走三米, …走到电梯)
ALONG_ON = re.compile(r"((?:沿着|顺着|沿)(?:这条)?(?:走廊|过道|楼道|通道))(?:一直)?(?:往前|向前|朝前)?"
                      r"(?:一直)?(?:走|前进|移动|行走|直走|走过去)(?:下去)?(?=$|,|然后|再|接着)")
# 穿过走廊, 走过这条过道: to its far end (it was no order)
THROUGH = re.compile(r"(?:穿过|穿越|走过|通过)(?:这条)?(走廊|过道|楼道|通道)(?=$|,|然后|再|接着)")
# 经过a303去a305, 先路过大厅再去a305, 通过走廊去a305: by way of the one, then to the other (a305, or
# the one passed, was lost)
VIA = re.compile(r"(?:先)?(?:经过|路过|途经|经由|取道|通过|穿过)([^,然再去到进上下]{1,10}?)(?:然后|再|后)?"
                 r"(?=去|到|走到|前往|回到|进入|进|上|下)")


def _via(m: re.Match) -> str:
    """经过a303 passes its door (it is no visit inside); 通过门口进入a306 goes in by the door anyway."""
    place = m.group(1)
    if place in ("门口", "门", "房门", "大门"):
        return ""
    return f"去{place}门口然后" if re.fullmatch(r"[a-z]\d{3}", place) else f"去{place}然后"


# 离火焰远一点, 离危险品远点: away from the thing, a little (离开火焰一点)
AWAY_A_LITTLE = re.compile(r"(?<![开远])离([^,离]{1,8}?)(?:远|更远)(?:一)?(?:点|些)(?:儿)?")

# 恢复原位, 恢复到原来的位置: back there (恢复 alone is no verb of going)
RESTORE_PLACE = re.compile(r"恢复(?:到)?(?=原来的位置|原来的地方|原位|原处|初始位置)")
# 拍照片: 拍照, not 拍照 and a thing called 片
PHOTO_WORD = re.compile(r"拍(?:照|相)片")
# 等我一下, 在门口等我们: wait (for the operator)
# 在a301等我, 在大门口等着: be there and wait (it waited where it stood); 在这里等 is a wait where
# the robot is (its 这里 asked for a direction)
WAIT_AT = re.compile(r"(?:(?<=^)|(?<=,)|(?<=然后)|(?<=再)|(?<=先))在(?!这里|这儿|这边|那里|那儿|那边|此处|原地|原处|原位)"
                     r"([^,在等待]{1,10}?)(?=等|待|停留|原地待命)")
WAIT_HERE = re.compile(r"(?:就)?在(?:这里|这儿|此处|原地)(?=等|待|停留)")
WAIT_FOR_ME = re.compile(r"(?<=[等候])(?:我|我们)(?:一下|一会儿?|片刻)?")
# 去a301等一会, 走到门口停一下: after an action, a wait there (等待: Keep), not a halt of what is
# queued; said first (等一下, 先停一下) it is still the Stop, unless a 等 has what to do after it
# (等一下再剪, 稍等一下然后前进: the wait, then that; 停一下再左转 halts what runs, then turns)
WAIT_AWHILE = re.compile(r"稍等一下|稍等|等一会儿|等一会|等会儿|等一下|等一等|等下|等会|停一会儿|停一会|停一下|停一停")
_WAIT_THEN = re.compile(r",?(?:再|然后|之后|以后)(?!说)")     # 等一下再剪: a wait, then the cut (not a halt)
_WAIT_LEAD = re.compile(r"^(?:[,，\s]|请|先|麻烦|你|就|然后|再|哎|唉|喂|嗯|啊|哦|噢|诶|欸|呃|好的|好|那|快|赶紧|马上|立刻)*$")
# 保持这个姿势十秒: the pose as it is (这个 points at nothing); 保持这样, 保持原样: hold still
HOLD_THIS = re.compile(r"(?<=保持|维持)(?:这个|这种|这样的?)(?=姿势|姿态|状态|样子|位置)")
HOLD_STILL = re.compile(r"(?<=保持|维持)(?:这样子?|原样|原状)(?![的姿状])")
# 左臂往下放一点, 把左臂往下放到底: lower it (放 alone would be a Take of nothing)
LOWER_IT = re.compile(r"(?:往|向|朝)下(?:放下|放(?!低)|降(?!低))(?:到底|到最低)?(?!到|在|进)")

# 左臂再往上一点: 再 after a part is "more", no second clause (左臂, then 往上一点 of the robot)
# (the part said first, as the one moved: 伸出一号腿再向南边走 keeps its 再, a second clause)
PART_MORE = re.compile(r"(^|,)((?:左|右)(?:臂|手|肢)|机身|身体|躯干)再(?=往|向|朝)")

# 身体回正, 机身转回来: the body square on the legs again, said as 身体朝前转
BODY_SQUARE = re.compile(r"(机身|身体|躯干)(?:再)?(?:回正|摆正|转正|转回来|转回去|转回原位|恢复正向|恢复水平|回到正前方)")
# 身体左转十五度然后回正: a bare 回正 after the body was named is the body's
BARE_SQUARE = re.compile(r"(?:(?<=然后)|(?<=,))(?:再)?(?:回正|摆正|转正|恢复正向)(?=$|,|然后)")

# 送包裹到图书馆, 运箱子到a306: a thing carried somewhere without 把 is 把包裹送到图书馆 (a Take)
CARRY_TO = re.compile(r"(?<![把将])(送|运送|搬运|运)([^,把将到]{1,8}?)(?:到|去|至)(?=[^,])")

# 那边是什么, 前面是什么东西: the question asks to look there (前面有什么 does already)
WHAT_IS = re.compile(r"^((?:那边|那里|那儿|这边|这里|这儿|前面|后面|左边|右边|前方|后方|左侧|右侧|左面|右面|左前方|右前方)"
                     r"(?:的)?)(?:是|有)?(?:什么|啥)(?:东西)?(?:呢|啊|呀)?,*$")

# 前面有人吗, a306里有危险品吗: the question asks what 前面有没有人 asks (look there)
HAS_ANY = re.compile(r"^([^,]{0,12}?)(?<!没)(?<!还)有(?!没有|什么)([^,]{1,10}?)吗,*$")

# 把包裹移到a301, 把危险品丢到防爆罐里: after 把, a verb of moving a thing to somewhere is 放到
# (a Take); alone, 移到左边 is the robot moving, and so is a part of it (把左臂移到前面)
BA_MOVE_TO = re.compile(r"(把(?!机身|身体|躯干|[左右](?:臂|手|肢|侧肢体)|手|胳膊|腿|[1-6一二三四五六]号|第|夹|钳|剪|窥|内窥|摄像|相机)[^,把]{1,12}?)"
                        r"(?:移到|挪到|丢到|扔到|移动到|转移到|运送到|拿到|搬运到)")

# 把易燃物搬出去, 把包裹带出房间, 把危险品搬出a306: take it, leave (the room it lies in, or the place
# said), set it down there (搬出去 was a Leave of a place named 易燃物; 拿出来 is still TakeOut)
CARRY_OUT = re.compile(r"把([^,把]{1,12}?)(?:搬|带|拿|运|送|移)出(?:去|(?!来)([^,然再]{1,8}?)(?:去)?)(?=$|,|然后|再|接着)")
# 拍照发给我, 拍张照片传回来: the camera streams to the console anyway; the sending is no second order
PHOTO_SENT = re.compile(r"(?<=拍照)(?:然后|并)?(?:发|传|送)(?:过来|回来)?(?:给|到)?(?:我们|我|控制台|这边|这里)?(?:看看|看)?")
# 降低高度, 提高机身高度: the body's height, lowered or raised (高度 was a thing to put down or pick up)
BODY_HEIGHT = re.compile(r"(降低|放低|减小|减少|提高|升高|增加|抬高)(?:身体|机身|车身|躯干)?(?:的)?高度")
# 换上剪刀, 准备夹钳, 拿出剪子: the tools stay on their limbs, so readying one is holding it out
# (伸出剪刀; it was no order, or a PickUp with no object); 使用剪刀剪断电线 keeps its 使用
TOOL_READY = re.compile(r"(?:换上|装上|换成|换用|切换到|切换成|准备好|准备|拿出|亮出|掏出|启用|使用|用上)(?:你的)?"
                        r"(夹钳|夹子|钳子|夹爪|机械爪|剪刀|剪子|剪钳|内窥镜|窥镜|探杆)(?:来)?(?=$|,|然后|再|接着)")
# 打开窥镜, 关闭探杆: the speculum out or back (打开 was a Loosen, 关闭 no order)
SPECULUM_SWITCH = re.compile(r"(打开|开启|启动|关闭|关掉|关上)(窥镜|内窥镜|探杆|探测杆|窥视杆|伸缩杆)")
# 出门左转, 出门然后直走: out of the room, then the rest (出门 was a Turn's place)
OUT_THE_DOOR = re.compile(r"(?:^|(?<=,)|(?<=然后))(?:走)?出门(?:后|以后|之后)?(?=[左右]转|向|往|朝|直走|然后|,|$)")
# 出了a306左转, 出了电梯往前走: leave it, then the rest (出了a306 was a Turn's place)
OUT_OF = re.compile(r"(?:^|(?<=,)|(?<=然后))(?:走)?出了(?!门)([^,然再]{1,8}?)(?:后|以后|之后)?(?=[左右]转|[左右]拐|向|往|朝|直走|然后|,)")
# 在走廊尽头左转, 在a301门口右拐: go there, then turn (the Turn had the place, 找不到走廊尽头)
TURN_AT = re.compile(r"(?:^|(?<=,)|(?<=然后))在(?!这里|这儿|这|原地|此处|那)([^,然再]{1,10}?)(?=[左右]转|[左右]拐|掉头|转身|向[左右]转)")
# 依次检查a301到a305, 检查a301至303: every room from the one to the other, on one floor (a301到a305
# looked in a301, then at a thing named a305)
ROOM_RANGE = re.compile(r"(?<![a-z\d])([a-z])(\d)(\d{2})(?:到|至|~|-|—)\1?(\d)(\d{2})(?![\d之])")


def _room_range(m: re.Match) -> str:
    letter, floor, first, floor2, end = m.group(1), m.group(2), int(m.group(3)), m.group(4), int(m.group(5))
    if floor2 != floor or not first < end <= first + 20:
        return m.group(0)           # a309到a501 spans two floors; a305到a301 is no run
    return "、".join(f"{letter}{floor}{k:02d}" for k in range(first, end + 1))


# 停在这里, 就在这停下, 在原地停住: stop where it is (这里 asked for a direction)
STOP_HERE = re.compile(r"(?:就)?(?:停在(?:这里|这儿|这|此处|原地)|在(?:这里|这儿|这|此处|原地)停(?:下来|下|住|一下)?)")
# 停在a301门口, 停到电梯口: go there (and stop: the walk ends there); it was a Stop, the place lost
STOP_AT = re.compile(r"(?<![暂])停(?:在|到)(?!这里|这儿|这|此处|原地|那)([^,然再停]{1,10}?)(?=$|,|然后|再)")
# 在楼梯口停下, 然后在a301门口停住: go there (it was a Stop where the robot stood)
STOP_IN = re.compile(r"(?:^|(?<=,)|(?<=然后)|(?<=再))在(?!这里|这儿|这|此处|原地|那)([^,然再停秒分后]{1,10}?)"
                     r"停(?:下来|下|住|止)?(?=$|,|然后|再)")
# 五秒后前进, 然后三秒之后左转: wait that long, then the rest (the wait was dropped)
DELAY_FIRST = re.compile(r"(?:^|(?<=,)|(?<=然后))(?:请)?((?:\d+(?:\.\d+)?|[零一二三四五六七八九十两半百]+)(?:秒钟|秒|分钟|分))"
                         r"(?:之后|以后|后)(?:再)?(?=.)")
# 走到房间中央, 去a306中间: the room's own point (where 去a306 ends); the centre word named nothing
MIDDLE_OF = re.compile(r"(房间|屋子|大厅|会议室|实验室|走廊|[a-z]\d{3})(?:的)?(?:正中间|中间|中央|中心|正中)")
# 危险物品, 易燃物品: the world's 危险品, 易燃物 (危险物品 was a thing nobody knew)
GOODS_WORD = re.compile(r"(危险|易燃|易爆|爆炸)物品")
# 报告前方情况, 汇报一下周围的情况: look there and let the camera show it (报告位置 and 报告状态
# are questions the host answers from telemetry)
REPORT_SCENE = re.compile(r"(?:报告|汇报|说说|讲讲)(?:一下)?((?:前方|前面|周围|四周|左边|右边|后面|后方|现场|房间里|室内)?)(?:的)?(?:情况|状况|环境)")
# 报告一下你看到了什么, 告诉我你看见了什么, 汇报你发现的东西: a look, the camera showing it (a thing
# named 报告 was looked for, or nothing understood)
REPORT_SEEN = re.compile(r"(?:请)?(?:报告|汇报|告诉我|说说|说一下|讲讲|描述)(?:一下)?(?:你|机器人)?(?:都)?"
                         r"(?:看到|看见|发现|拍到|观察到)(?:了)?(?:些)?(?:的)?(?:什么|啥|哪些|东西|情况)?(?:东西)?(?=$|,)"
                         r"|(?:^|(?<=,))(?:你|机器人)(?:都)?(?:发现|拍到|观察到)(?:了)?(?:些)?(?:什么|啥)(?:东西)?(?=$|,)")
# 一直往前走, 一直后退: on that way as far as it is free (it walked 1 m); 一直走到电梯 keeps its place
# 向前走十米，遇到障碍就停下, 往前走，碰到墙就停: the robot never walks into a wall (the planner
# refuses a walk longer than the way is free), so after a walk of a measure the guard says nothing
# more; after a walk of none it is the walk up to the wall (往前走到墙边: it walked 1 m and then
# went to a thing named 障碍)
GUARD_STOP = re.compile(r",?(?:如果|要是)?(?:遇到|碰到|撞到|遇见|碰上)(?:了)?(?:障碍物?|墙壁?|东西|墙)(?:的话)?,?"
                        r"(?:就|要|则)?(?:马上|立刻|立即)?(?:停下来|停下|停止|停住|停)$")
_GUARDED_WALK = re.compile(r"(?:走|前进|前行|后退|移动)$")


def _guarded(t: str) -> str:
    m = GUARD_STOP.search(t)
    if m is None or m.start() == 0:
        return t
    walk = t[:m.start()]
    if _GUARDED_WALK.search(walk) and not any(q.cls == "dis" for q in find_quantities(walk)):
        return walk + "到墙边"
    return walk


# 往前走过两个门, 向前走过三个房间: up to the door of the second (third) room ahead (it walked to a
# thing named 门); 走过第一个门 already says which
PAST_DOORS = re.compile(r"((?:往前|向前|朝前)?(?:走|移动))过([一二两三四五六七八九1-9])个(?:门口|门|房间)")
# 撤回上一条指令, 撤销刚才的命令: the command withdrawn, as 取消刚才的指令 (撤回 alone draws a limb back)
WITHDRAW = re.compile(r"(?:撤回|撤销|取消)(?:上一条|上一个|上条|刚才的|刚刚的|之前的|前一条|这条|那条|这个|那个)?(?:指令|命令|任务)")
# 左臂撤回来, 把剪刀撤回去: the limb or tool drawn back (撤回来 alone is the robot's retreat)
LIMB_WITHDRAW = re.compile(r"((?:左|右)(?:臂|手|肢)|[一二三四五六1-6]号腿|剪刀|夹钳|窥镜|内窥镜|夹子|钳子)撤回(?:来|去)?")
KEEP_GOING = re.compile(r"一直(往前|向前|朝前|往后|向后|往左|向左|往右|向右)?(?:走|前进|后退|行走|移动)(?:下去)?(?=$|,|然后|再|接着)")
# 往左前方走三米, 向右后方退一米, 转向左前方, 看看右前方: a direction between two (spec commands.md
# has none) is a turn by 45° (135° behind) and then the walk ahead, or the look; a retreat keeps
# facing forward (右后方退 turns left and backs away). 左前方的包裹 is the one on the left (右前方
# walked right; 左前方 was a place nobody knew); 左前腿 is a leg.
_DIAG = r"(左|右)(前|后)(?:方向|方|侧|边)?(?![方向侧边腿足脚肢爪轮])"
DIAGONAL_MOVE = re.compile(r"(?:往|向|朝|沿)?" + _DIAG + r"(?:方向)?(?:慢慢|快速|缓慢)?(?:地)?"
                           r"(后退|倒退|退后|后撤|撤退|撤|退|走|前进|移动|行走|行进|挪动|挪|跑|爬)")
DIAGONAL_TURN = re.compile(r"(?:转向|转到|转身(?:朝向|面向|向|朝)?|面向|面朝|朝向|对准)" + _DIAG +
                           r"|(?:往|向|朝)" + _DIAG + r"(?:转身|转过去|转一下|转动|转)")
DIAGONAL_LOOK = re.compile(r"(?:看看|看一下|看下|瞧瞧|观察一下|观察|查看一下|查看|检查一下|检查)" + _DIAG + r"(?![的有])"
                           r"|(?:往|向|朝)" + _DIAG + r"(?:看看|看一下|看|观察|瞧)")
DIAGONAL_NOUN = re.compile(_DIAG + r"(?=的)")
# 左前方有没有人 (HAS_ANY's): turn that way, then look for it
DIAGONAL_HAS = re.compile(r"(?:^|(?<=,))" + _DIAG + r"(?=有没有)")
_BACKING = ("后退", "倒退", "退后", "后撤", "撤退", "撤", "退")


def _diagonal_turn(side: str, fb: str) -> str:
    return f"{side}转{45 if fb == '前' else 135}度"


def _diagonal_move(m: re.Match) -> str:
    side, fb, verb = m.group(1), m.group(2), m.group(3)
    if verb in _BACKING:        # backing away that way faces the opposite front diagonal
        return f"{'右' if side == '左' else '左'}转{45 if fb == '后' else 135}度,后退"
    return _diagonal_turn(side, fb) + ",向前走"


def _diagonal(m: re.Match) -> str:
    side, fb = (m.group(1), m.group(2)) if m.group(1) else (m.group(3), m.group(4))
    return _diagonal_turn(side, fb)


# 匍匐前进, 蹲着走, 猫着腰走: the body lowered, then the walk (匍匐前进 walked standing; 猫腰 was a place)
CROUCH_WALK = re.compile(r"(?:^|(?<=,)|(?<=然后))(?:匍匐|趴着|蹲着|猫着腰|猫腰|弯着腰|弯腰|压低身体|放低身体|低姿态|低姿势)(?:地)?"
                         r"(前进|前行|走|行走|移动|爬行|爬)")
# 去a306待一分钟, 待十秒: stay that long (待 and its time were lost); 待命 is its own word
STAY_FOR = re.compile(r"(?<![等期招接对款看虐担])(?:待着|呆着|待|呆)(?=(?:\d+(?:\.\d+)?|[一二两三四五六七八九十半几]+)(?:秒钟|秒|分钟|分|小时|会儿|会))")
# 转一圈看看, 原地转一圈观察: a look all round (原地转一圈 alone still asks which way)
LOOK_ROUND = re.compile(r"(?:原地)?(?:转|旋转|转动)(?:一圈|一周|360度)(?:地)?(?:看看|看一看|看|观察|观察一下|查看|侦察)")
# 向四周看看, 朝周围观察一下: all round (a thing named 四周)
LOOK_ALL_ROUND = re.compile(r"(?:向|朝|往)(?:四周|周围)(?:看看|看一看|看一下|看|观察一下|观察|查看)")
# 检查完报告情况, 到了a306告诉我: what it saw and where it is reach the console by themselves; the
# report asked for is no second order (检查完报告情况 looked for a thing named 完; 到了a306告诉我 was
# no order at all)
REPORT_WHEN_DONE = re.compile(r"(?<=检查|查看|观察|侦察)完(?:毕|了)?([a-z]?\d{0,4}(?:房间)?)(?:以?后|之后)?,?(?:向我|给我)?"
                              r"(?:报告|汇报|告诉我)(?:一下)?(?:情况|结果)?")
REPORT_ON_ARRIVAL = re.compile(r"^(?:到了|到达|走到)([^,]{1,12}?)(?:以?后|之后|的时候)?(?:就)?,?"
                               r"(?:告诉我|通知我|报告(?:一下)?|说一声|跟我说)$")
# 注意左边, 警戒: watch that side, or all round (no order)
WATCH = re.compile(r"(?:^|(?<=,)|(?<=然后))(?:注意|留意|盯住|盯着)(左边|右边|前面|后面|前方|后方|左侧|右侧|周围|四周)(?:的情况|的动静|情况|动静)?"
                   r"|(?:^|(?<=,)|(?<=然后))(?:保持)?(?:警戒|戒备|警惕)(?:周围|四周)?")
# 向前冲, 往前冲三米: forward, fast (no order)
DASH = re.compile(r"(?:向前|往前|朝前)冲(?:过去)?")
# 去a303看看然后回来报告: come back (the report is the camera's; it looked for a thing named 报告)
BACK_TO_REPORT = re.compile(r"(回来|回去|返回)(?:向我|跟我|给我)?(?:报告|汇报)(?:一下)?(?:情况)?")
# 站在门口, 站到电梯口: go there (no order); 站在这里 and 站在原地 are stops
STAND_AT = re.compile(r"(?:^|(?<=,)|(?<=然后))站(?:在|到)(?!这里|这儿|这|原地|此处|那)([^,然再]{1,10}?)(?=$|,|然后|再)")
STAND_HERE = re.compile(r"站(?:在)?(?:这里|这儿|原地|此处)(?:不动|别动|不要动)?")
# 搜索整层楼, 把这层楼都查一遍: every room on the floor (整层楼 was a place nobody knew)
WHOLE_FLOOR = re.compile(r"(?:搜索|检查|查看|巡查|排查|搜查|查)(?:一遍|一下)?(?:整层楼|整个楼层|整层|这层楼|这一层|本层)"
                         r"|把(?:整层楼|整个楼层|这层楼|这一层|本层)(?:都|全部)?(?:搜索|检查|查看|巡查|排查|搜查|查|搜)(?:一遍|一下)?")
# 带我去a306, 领我们到电梯: go there (the operator follows the camera; it was no order)
LEAD_ME = re.compile(r"(?:带|领)(?:我|我们)(?=去|到|前往)")
# 你能看到包裹吗, 看得见危险品吗: look for it from here (it walked up to the 包裹 first)
CAN_SEE = re.compile(r"^(?:你)?(?:能|可以)?(?:看到|看见|看得到|看得见|瞧见)([^,]{1,12}?)(?:吗|没有|了吗)$")
# 打开摄像头: the camera is always on; let it show what is there (it was a Loosen of the camera).
# 放大 alone (放大看看) is the picture's (beyond, as 停止录像 is: the camera streams all the time; it was a
# Stop, and 放大看看 a Take)
CAMERA_ON = re.compile(r"(?:打开|开启|启动)(?:摄像头|相机|摄像机|镜头)")
ZOOM = re.compile(r"^(放大|缩小|拉近|拉远)(?:一点|一下|点)?(?=$|看看|看一下|看一看|来看|了看)")
# 前进两米左右, 右转三十度左右: 左右 after a measure is "about" (it was the left, the measure lost)
ABOUT = re.compile(r"(?<=[度米步秒分钟层圈])(?:左右|上下)(?![转边侧方面手臂肢])")
# 往回转, 向回拐, 转回头: turn round (it was a Move and a Turn, both asking which way)
TURN_BACK = re.compile(r"(?:往|向|朝)回(?:转|拐)(?:身)?(?!动)|转回头|回过头(?:来|去)?")
# 把右边的手臂抬起来, 左边那只机械臂: the limb on that side (it was a thing named 臂 to pick up,
# or a pointing at a 手臂)
LIMB_SIDE = re.compile(r"([左右])(?:边|侧|面)(?:的)?(?:那只|那条|这只|这条|那个)?(?:手臂|胳膊|机械臂|臂)")
# 转回来, 转回去, 转回原来的方向: a turn that undoes the last one (anaphora.turn_back writes its way
# in); it was a Turn and a MoveBack, the walk back never said
TURN_BACK_AGAIN = re.compile(r"转回(?:到)?(?:来|去|原来的?(?:方向|朝向|位置)|原方向|原位)(?=$|,|然后|再|吧|接着|之后|\.)")
# 回到原来的方向, 恢复之前的朝向: the turn back (it was a walk asking which way)
FACING_BACK = re.compile(r"(?:回到|恢复|恢复到|回复到?|转回到?)(?:原来|之前|刚才|原先)的?(?:方向|朝向)")
# 恢复行走模式, 回到六足行走, 切换到步行状态: both limbs down, walking on six legs (it was a walk
# asking which way, or to a thing named 状态)
WALKING_MODE = re.compile(r"(?:恢复|回到|切换到|切回|换回|回复)(?:到)?(?:正常的?|六足的?)?(?:行走|步行)(?:模式|状态|姿态)"
                          r"|(?:恢复|回到|切换到|切回|换回)(?:到)?六足(?:行走|站立|模式|状态)?")
# 把手臂都放下, 两个手臂都抬起来, 放下手臂: both limbs (it put down or lifted a thing named 手臂都)
BOTH_ARMS = re.compile(r"(?<![左右])(?:两个|两只|两条)?(?:手臂|胳膊|机械臂)都(?=放|抬|举|收|伸|缩)"
                       r"|(?<![左右两只条个])(?:手臂|机械臂|胳膊)(?=放下|放低|收回|缩回)|(?<=放下)(?:手臂|机械臂|胳膊)")
# 去隔壁房间, 检查对面的房间: the room next door or across the corridor (planning finds it; 对面的
# 房间 was a bare 房间)
NEIGHBOUR = re.compile(r"(隔壁|旁边|相邻|对面|对门)(?:的)?(?:那个|那间)?(?:房间|屋子|屋)|隔壁(?![房屋的])")
# 去最近的房间, 离你最近的那个房间: the room whose door is nearest (planning finds it; 最近的 was dropped)
NEAREST_ROOM = re.compile(r"(?:离(?:我|你|机器人|这里|这儿))?最近的(?:那个|那间|一个|一间)?(?:房间|屋子|屋)")
# 下一个房间, 去下一间: the nearest room ahead (it walked down, 下, or to a bare 房间)
NEXT_ROOM = re.compile(r"下一(?:个|间)(?:房间|屋子|屋)?|下个(?:房间|屋子|屋)")
# 进入左边第二个房间, 去第三个房间, 走到右边第一个门口: counted from the robot, on that side (ahead when
# no side is said): 近处房间 for the first, 第二近处房间 for the second … (planning counts the doors);
# the side was the walk's way and the count was dropped, or read as a place 第三
ORDINAL_ROOM = re.compile(r"(?:(?:往|向|朝)?(左|右|前)(?:手)?(?:边|侧|面|方)?(?:的)?)?第([一二三四五六七八九]|[1-9])(?:个|间|扇|道)"
                          r"(房间|屋子|屋|门口|门)(?![牌卡])")
_ORDINAL = {str(i): w for i, w in enumerate("一二三四五六七八九", 1)}


def _ordinal_room(m: re.Match) -> str:
    side = {"左": "左边的", "右": "右边的"}.get(m.group(1), "前面的")
    n = _ORDINAL.get(m.group(2), m.group(2))
    return side + ("" if n == "一" else "第" + n) + "近处房间" + ("门口" if m.group(3).startswith("门") else "")


# 把桌上的瓶子拿起来, 放在桌上: the 桌子 (上 was a direction up, 桌上 a thing of its own)
TABLE_ON = re.compile(r"(?<![书餐饭课讲供茶牌圆方长议验脑公])桌(?=上|下|旁|边|底下)")
# 到处看看: a look all round (到 was a walk asking which way)
EVERYWHERE = re.compile(r"到处(?=看|查|找|观察|搜)")
# 找人, 寻找人: a look for people (a place named 人 was looked for)
FIND_PEOPLE = re.compile(r"(?:寻找|找找|找一下|找|搜寻|搜索)(人)(?![员质民工])")
# 把包裹扔了, 把东西丢了: set it down (扔掉; not a lexicon word: speech correction would hear 冷了 as 扔了)
THROWN = re.compile(r"(把[^,把]{1,12}?)(?:扔|丢)(?:掉)?了(?=$|,|然后|再)")
# 进去之前先看看, 剪断电线以前先拍照: the one said second comes first (it came after)
BEFORE_FIRST = re.compile(r"^([^,]{1,20}?)(?:之前|以前),?先([^,].*)$")
# 再近一点, 再远一点: a little closer (ahead) or farther (back) (no order)
NEARER = re.compile(r"^(?:再)?(?:近|靠近|靠前|远|离远)(?:一点|一些|点)(?:儿)?$")
# 把a302的包裹拿到这里来: bring it here, where the robot set out (拿过来; 这里 asked for a pointing).
# 离我最近的包裹: the nearest (no order)
TO_HERE = re.compile(r"(拿|带|送|搬|运)(?:到|回)(?:我)?(?:这里|这儿|这边)(?:来)?")
NEAREST = re.compile(r"离(?:我|你|机器人|这里|这儿)最近的")
# 把包裹拿过来, 把那个箱子给我带回来: pick it up and come back with it (the robot stayed by the 包裹)
BRING_BACK = re.compile(r"(把[^,把]{1,12}?)(?:给我|帮我)?(?:拿|带|送|搬|运|取)(?:回|过)来(?=$|,|然后|再|吧)")
# 小心一点慢慢往前走: the 一点 of 小心一点 is how careful, not a little distance
CAREFUL = re.compile(r"(小心|注意|仔细|认真|当心)(?:一点儿?|点儿?|一些|些)")

# 检查所有房间, 每个房间, 全部的房间: every room, one place word (各房间) the planner expands; 所有 and
# 全部 alone are stop words
# 上五楼, 坐电梯下三楼, 从楼梯上五楼: to that floor (by the elevator or the stairs when said); it
# was no order (上两层 counts floors: COUNTED_FLOORS)
FLOOR_BY_NUMBER = re.compile(r"(?:(?:从|走|爬|沿着?|通过|经|坐|乘|搭)?(电梯|楼梯))?(?:往)?(?<!马)([上下])(?:到)?"
                             r"((?:[一二三四五六七八九十]|\d){1,2})楼(?![梯道顶层])")
_FLOOR_VIA = {"电梯": "坐电梯", "楼梯": "走楼梯", None: ""}
# 上两层楼, 坐电梯下两层, 往上走一层: floors counted from the robot's (planning counts them); said as
# 下楼两层, the Move down whose target 两层 the planner reads (去三层 is a floor by its number)
COUNTED_FLOORS = re.compile(r"(?:坐|乘|搭)?(?:电梯)?(?:往|向)?([上下])(?:楼)?(?:走)?([一二两三四五六七八九\d])层(?:楼)?")
# 横着走, 侧着向左走, 向右侧移: walking sideways, the legs stepping across (the body keeps its heading)
# is 横移; with no side said the Move needs one (rule 9: planning would walk ahead)
SIDEWAYS = re.compile(r"(?:(?:往|向|朝)(左|右)(?:边|侧)?)?(?:横着|侧着|横向|侧向|侧身|侧面)(?:(?:往|向|朝)(左|右)(?:边|侧)?)?"
                      r"(?:走|移动|行走|挪动|挪|移|前进)|(?:(?:往|向|朝)(左|右)(?:边|侧)?)?侧移(?!动)")
ALL_ROOMS = re.compile(r"(?:所有的?|全部的?|每一?个|每一?间|各个|各)(?:房间|屋子)")
# 检查其他房间, 剩下的房间也检查一下, 其余的所有房间: every room but the one the robot is in and those it
# has just been in (其他各房间, the planner expands; it was no order); 去别的房间, 换个房间: another room,
# the nearest (近处房间)
ANOTHER_ROOM = re.compile(r"(?:(?<=去|到|进)|(?<=进入|走到|走进))(?:一个|一间)?(?:别的|另一个|另一间|另外一个|另外一间)(?:房间|屋子)"
                          r"|(?<![a-z\d])换(?:一)?(?:个|间)(?:房间|屋子)")
OTHER_ROOMS = re.compile(r"(?:其他|其它|其余|剩下|剩余|另外|别)的?(?:所有的?|全部的?|每一?个|几个|那几个|那些|几间)?的?"
                         r"(?:房间|屋子)")

# 把所有危险品放进防爆罐, 剪断全部电线, 每个易燃物: every such thing, one object word (各危险品,
# the lexicon has 各 + each object word) the planner expands (Preprocessor: only before an object)
EACH_THING = "(?:所有的?|全部的?|每一?个|一切|各个|各)"
EACH = "各"
# 把电线都剪断, 把房间都检查一遍: 都 after one thing word is every such thing (房间都 was a thing);
# 把易燃物和危险品都… joins its things already
ALL_OF = "都(?=[^,]{0,2}?[\u4e00-\u9fff])"

# 向左再走两米, 往前接着走: the adverb before the way (再 cut the clause: it walked 2 m ahead, not left)
WAY_THEN_AGAIN = re.compile(r"((?:往|向|朝)(?:左|右|前|后|东|西|南|北|上|下)(?:手)?(?:边|面|方|侧)?)(再|接着|继续|又|先)"
                            r"(?=[^,]{0,3}?(?:走|转|退|移|挪|前进|后退|行走|爬|拐))")
# 走回去, 走回来: back (a walk that asked which way, then a step back)
WALK_BACK = re.compile(r"(?:走|跑|退)(回去|回来)")
# 往左手方向走两米: that side (the left limb walked, ahead)
HAND_SIDE = re.compile(r"([往向朝])(左|右)手(?:的)?(?:方向|那边|那侧|侧)")
# 左右看看, 前后看看: a look all round (it looked left only); 左右转一下 turns a little each way
LOOK_BOTH_WAYS = re.compile(r"(?:^|(?<=,)|(?<=然后)|(?<=再))(?:左右|前后|四下|上下左右)(?:看看|看一看|看一下|观察一下|观察|张望)")
TURN_BOTH_WAYS = re.compile(r"(?:^|(?<=,)|(?<=然后)|(?<=再))左右(?:转|转动|摆动|扭)(?:一下|一点|下)?(?=$|,|然后|再)")
# 下一步去a306, 然后下一步左转: "next" (接下来), not a step's distance
NEXT_STEP = re.compile(r"下一步(?:是|就是|要|你|再|就)?(?=[^,])")
# 放手, 松手, 撒手: let go (the clamp opens; 放手 was a Take to a place named 手, 松手 no instruction)
LET_GO = re.compile(r"(?:^|(?<=,)|(?<=然后)|(?<=再))(?:放手|松手|撒手)(?:吧)?(?=$|,|然后|再)")
# 把包裹放在原地, 放在脚下: set it down where the robot is (a Take with nowhere to take it; 放到地面上
# stays the corpus's Take to the 地面)
SET_DOWN_HERE = re.compile(r"(把[^,把]{1,12}?)(?:放|搁|摆)(?:在|到)(?:原地|脚下)(?:就行|就好|吧)?(?=$|,|然后|再)")
# 一边走一边观察, 边走边看: walking ahead with the camera on (the walk asked which way)
WALK_AND_LOOK = re.compile(r"(?:一边|边)(?:走|前进|移动|往前走|向前走)(?:一边|边)(?:看|观察|侦察|搜索|查看)(?:看)?")
# 转个圈: a whole turn (a thing named 个圈; 原地转圈 stays a turn of no size said)
TURN_ROUND = re.compile(r"(?<=转)个圈")
# 靠近可疑包裹仔细观察一下: how the look is done, not part of the thing (可疑包裹仔细 was walked to)
CLOSELY = re.compile(r"(?:仔细|认真|好好|细致)(?:地)?(?=观察|看|检查|查看|搜索|侦察|搜查)")
# 快撤, 赶紧撤: back off, fast (no instruction)
RETREAT_FAST = re.compile(r"(?<![加很])(?:快|赶快|赶紧|迅速)(?:撤|退)(?:退|离|回来|回去)?(?=$|,|!)")
# 转移可疑包裹, 把包裹转移, 转移到a301: 转移 moves a thing (a turn, 转, and a walk, 移, were read)
MOVE_THING = re.compile(r"转移(?!到|至|去)")
MOVE_SELF = re.compile(r"(?:^|(?<=,)|(?<=然后)|(?<=再))转移(?=到|至|去)")
# 检查完毕返回, 检查完后离开, 搜索完毕返回起点: the look, then the next (a thing named 完毕 was looked
# for); 检查完a301再去a302 keeps its place
LOOK_DONE = re.compile(r"(检查|观察|搜索|搜查|侦察|查看|巡逻|巡查)(?:完毕|完成|结束|完(?=了|后|以后|之后|$|,))(?:了)?"
                       r"(?:以后|之后|后)?,?")
# 任务完成回来吧: the report is no order (回来 walked to a thing named 任务)
TASK_DONE = re.compile(r"^(?:任务|工作)(?:已经)?(?:完成|结束|做完|完毕)(?:了)?(?:吧)?,?(?=[^,])")
# 把电线剪断后退出房间: after cutting, out of the room (后退 walked back to a place named 出房间)
AFTER_EXIT = re.compile(r"(?<=[断完好起下了])后(?=退出|撤出)")
# 前进两米后，左转, 左转后再走两米, 拿起包裹后，左转: 后 ending a clause is "after" (以后); it was the
# way backward, so the walk went back 2 m and the turn was 180° (a comma is where speech puts one).
# 向后, 往后, 退后, 然后, 之后, 最后, 背后, 左后 keep theirs
AFTER_CLAUSE = re.compile(r"(?<![往向朝然之以随最背身前落左右后稍今此过事而退靠在延推])后(?=,|再|然后|接着|就|$)")
# 进入a306前，先观察一下, 剪断电线前先拍照: "before" (之前), so the one said second comes first
# (BEFORE_FIRST); it was the way forward, done in the order said (the cut before the photo)
BEFORE_CLAUSE = re.compile(r"(?<![往向朝之以提目眼门跟面当])前(?=,?先)|(?<=[进出]门)前(?=,?先)")
# 往前头走, 往后头退两步: 前头 and 后头 are ahead and behind (a thing named 头 was walked to)
FRONT_HEAD = re.compile(r"(往|向|朝)(前|后)头(?=走|退|移|挪|看|去|爬|跑|,|$)")
# 走到门口的时候停下, 到了a306的时候左转: once there, the next (a thing named 时候 was walked to);
# 经过a303的时候停一下 stops there
ARRIVE_WHEN = re.compile(r"((?:走到|到达|到了|来到|走进|进入|进了|经过|路过|走过)[^,]{1,10}?)(?:的)?时(?:候)?,?(?=[^,])")
# 放慢速度到五十, 加快速度到一百: the speed changed to a value, said as 把速度放慢到 (it walked to a 五十)
SPEED_VERB_FIRST = re.compile(r"(放慢|减慢|降低|加快|提高|提升|调快|调慢|调低|调高|增加|减少)速度(?=(?:到|至)[\d一二两三四五六七八九十百])")
# 回到刚开始的地方, 回到开始的位置: where the robot started (a thing named 方 was walked to)
START_SPOT = re.compile(r"(?:最|刚|一|刚刚)?开始(?:时|时候)?的(?:地方|位置|地点)|出发时的(?:地方|地点)")
# 绕开桌子走到a305, 绕过箱子去门口: the way there (planning keeps clear of furniture); it walked to
# the 桌子 and never to a305
# (避开火焰 keeps away from the fire: a Leave of its own)
AROUND_TO = re.compile(r"(?:绕开|绕过|绕着)(?:(?!然后|再)[^,]){1,8}?(?=走到|走去|去|到|前往|进入|(?<!前)进|走进)")
# 绕过障碍物继续前进, 避开障碍物向前走: the walk said after it (planning keeps clear of what is in
# the way; 前进 was read as 进, a walk into nowhere, and 障碍物 a thing to find)
PAST_OBSTACLE = re.compile(r"(?:绕开|绕过|绕着|避开|躲开|躲避|避让)(?:前面的|前方的|路上的)?(?:障碍物|障碍(?!物)|路障)(?:,|然后|再)?"
                           r"(?=[^,])")
# 绕过防爆罐, 绕开那个箱子, 绕到桌子后面, 去桌子的后面看看: to the thing's far side, 走到X后面 (a Move
# up to it, backward; planning finds the far side), 绕过防爆罐继续前进 on from there. 绕过X走到门口 is
# the way there (AROUND_TO); 绕着桌子走 goes round it, and 绕过去 has no thing.
GO_PAST = re.compile(r"(?:从(?P<side>左边|右边|左侧|右侧|旁边))?(?:绕开|绕过|绕到)(?![去来过回])((?:(?!然后|再)[^,]){1,8}?)"
                     r"(?:的)?(?:后面|后边|后方|背后)?(?:去)?(?=$|,|然后|再|看|检查|观察|继续|前进)")
# 走到箱子左边, 去防爆罐的右侧: beside the thing on that side (走到箱子旁边的左边: planning finds the
# side as the robot comes up to it); 向左走到箱子 is a walk leftward up to it
SIDE_OF_THING = re.compile(r"(去|到|走到|走去|躲到|藏到|移动到|绕到|站到)([^,]{1,8}?)(?:的)?(左边|左侧|右边|右侧)"
                           r"(?=$|,|然后|再|看|检查|观察|去)")
BEHIND_THING = re.compile(r"(?:去|到|走到|走去|躲到|藏到|移动到|绕到)([^,]{1,8}?)的(后面|后边|背后)(?=$|,|然后|再|看|检查|观察|去)")
# 朝哪边走, 往哪边转, 往哪里走: the way asked back (a thing or a place named 哪边 was gone to)
WHICH_WAY = re.compile(r"(?:朝|往|向)(?:哪一边|哪边|哪个方向|哪个方位|哪里|哪儿)(?:去)?(?=走|转|移|挪|看|去|前进|后退)"
                       r"|(?<![在有])(?:哪一边|哪边|哪个方向)(?=走|转|移|挪|前进|后退)"
                       r"|(?<=看)(?:哪一边|哪边|哪个方向)(?=$|,|呢|啊|\?)")
# 在走廊里巡逻, 巡逻一下走廊, 沿着走廊巡逻: from the corridor's nearer end to the other (走廊近头,
# 走廊远头: planning), looking at each (it looked once, from the corridor's middle)
# 巡逻走廊三次, 在走廊里来回巡逻两趟, 去走廊巡逻: that many walks from end to end (来回: there and
# back, two walks a time); at most REPEAT_MAX
_PATROL_COUNT = r"(?:一下|(?P<n{0}>\d+|[零一二两三四五六七八九十百千万]+)(?:次|遍|圈|趟|回|个来回))?"
PATROL_CORRIDOR = re.compile(r"(?:(?:在|沿着|沿|去|到)(?P<c1>走廊|过道|楼道)(?:里|上|中|内)?(?:去)?(?P<r1>来回)?巡逻"
                             + _PATROL_COUNT.format(1)
                             + r"|(?P<r2>来回)?巡逻(?:一下)?(?P<c2>走廊|过道|楼道)" + _PATROL_COUNT.format(2)
                             + r")(?=$|,|然后|再)")
# 左转三次, 向前走两米三次: the clause done that many times, one after the other (a thing named 三次
# was looked for); 向前走一米然后左转，重复三次 (反复两遍): all that was said before it. 重复一次 is
# once more. 1 to REPEAT_MAX times: another count is left as said, for the host to refuse
# (pipeline.repeats_out_of_range).
REPEAT_MAX = 10
_TIMES = r"(?P<n>\d+|[零一二两三四五六七八九十百千万]+)(?:次|遍)"
REPEAT_ALL = re.compile(r"(?:,|然后|再)*(?:重复|反复)(?:做|执行)?(?:以上|上面|上述|这些|这个|这样|刚才)?(?:的)?"
                        r"(?:动作|操作|步骤|过程|指令)?" + _TIMES + r"(?=$|,)")
REPEAT_CLAUSE = re.compile(r"(?:^|(?<=,))(?P<body>(?!再来|再做|重复|反复|再试|再说|来|做)[^,]*?[\u4e00-\u9fff\dm°])"
                           r"(?<![第每这那上下几多另前后])" + _TIMES + r"(?=$|,)")
_LEAD = re.compile(r"^(?:然后|接着|之后|再|并且|并)+")


def repeat_count(word: str) -> Optional[int]:
    """The number of ``REPEAT_ALL``/``REPEAT_CLAUSE``'s group ``n`` (三 → 3, 10 → 10), None if none."""
    from .numbers import cn_int

    return int(word) if word.isdigit() else cn_int(word)


def _patrol(m: re.Match) -> str:
    """PATROL_CORRIDOR: from the corridor's nearer end to the other, looking at each, that many times."""
    corridor = m.group("c1") or m.group("c2")
    word = m.group("n1") or m.group("n2")
    n = repeat_count(word) if word else 1
    if n is None or n > REPEAT_MAX or n < 1:
        return m.group(0)       # refused whole: repeats_out_of_range
    if (m.group("r1") or m.group("r2")) and word:
        n *= 2
    return f"走到{corridor}近头,观察" + f",然后走到{corridor}远头,观察" * n


def _repeated(t: str) -> str:
    """REPEAT_ALL, then REPEAT_CLAUSE: what is said that many times, joined by 然后."""
    m = REPEAT_ALL.search(t)
    if m:
        before, n = t[:m.start()].strip(","), repeat_count(m.group("n"))
        if before and n is not None and 1 <= n <= REPEAT_MAX:
            core = _LEAD.sub("", before) or before
            t = before + f",然后{core}" * max(n - 1, 1) + t[m.end():]

    def clause(c: re.Match) -> str:
        n = repeat_count(c.group("n"))
        if n is None or n < 2 or n > REPEAT_MAX:
            return c.group(0)
        body = c.group("body")
        core = _LEAD.sub("", body) or body
        return body + f",然后{core}" * (n - 1)

    return REPEAT_CLAUSE.sub(clause, t)


# 走到走廊中间, 回到走廊中央: the middle of the corridor (走廊半程, planning.world's 走廊中间; 中间 is a
# locative, so the walk went to the corridor the robot was in already)
CORRIDOR_MIDDLE = re.compile(r"(去|到|走到|回到|来到|移动到|前往|退到|停在)(走廊|过道|楼道)(?:的)?(?:正中间|正中央|中间|中央|中部|中段|正中)")
# 走到走廊的另一头: the corridor's end farther from the robot (走廊远头; a thing 另一头 was looked for)
OTHER_END = re.compile(r"(走廊|过道|楼道)(?:的)?(?:另一头|另一端|另外一头|另一侧尽头|那一头|那头)")
# 慢慢走过去, 快速走过去: a walk over there at that speed, the way left to a pointing (it was a
# change of speed alone)
PACED_OVER = re.compile(r"^(慢慢|缓慢|快速|快点|赶紧|迅速)(?:地)?(?:走|跑|移动|爬)?过去$")
# 右臂复位, 双臂归位: that limb lowered (复位 alone, RESET, is the whole robot's)
LIMB_RESET = re.compile(r"(左臂|右臂|双臂|两臂|左手|右手|双手)(?:复位|归位|回到初始位置|回到原位)")
# 看看四周, 观察一下周围的情况: a look all round (a thing named 四周 was looked for)
LOOK_AROUND = re.compile(r"(?:看看|看一下|看|查看|观察)(?:一下)?(?:四周|周围)(?:的)?(?:情况|环境)?(?=$|,|然后|再)")

# 恢复正常速度, 用正常速度走, 中速: the robot's default speed (no action, or a walk to a thing
# named 中速); 速度减半, 速度降到一半 one step down (it set 1 mm/s), 速度加倍 one up; 以一半的速度 slow
NORMAL_SPEED = re.compile(r"(?:恢复|回到|调回|改回|换回|回复)(?:到|成|为)?(?:正常|默认|原来|平常|普通|标准)(?:的)?速度"
                          r"|^(?:正常|默认)速度$")
NORMAL_PACE = re.compile(r"(?:用|以|按|按照)(?:正常|默认|平常|普通|标准|中等)(?:的)?速度|中速")
HALF_SPEED = re.compile(r"速度(?:降低|降|减|减少|放慢|调低|调慢)?(?:到|为|成)?(?:原来的)?一半|速度减半|减速一半"
                        r"|(?:降低|减少)一半(?:的)?速度")
DOUBLE_SPEED = re.compile(r"速度(?:加倍|翻倍|翻一倍)|加倍速度")
HALF_PACE = re.compile(r"(?:用|以)(?:原来的)?一半(?:的)?速度")
# 每秒走30厘米: a walk at that speed (it was a walk of 30 cm)
PER_SECOND_WALK = re.compile(r"(?<![米分厘毫\d.])每秒(?:钟)?(走|前进|移动|行走)([\d.]+|[一二两三四五六七八九十百点半]+)(米|厘米|毫米|公分)")


# 换回原来的步态, 恢复默认步态: the gait the robot walks in by default (回 was a walk back)
GAIT_BACK = re.compile(r"(?:换回|恢复|回到|改回|切回|调回|变回)(?:到|成|为)?(?:原来|默认|正常|平常|之前|以前|最初|初始)(?:的)?(?:步态|走法)")


def _go_past(m: re.Match) -> str:
    """GO_PAST: to the thing's far side, by the side said first (从左边绕过防爆罐)."""
    thing, side = m.group(2), m.group("side")
    by = f"走到{thing}旁边的{side[0]}边," if side and side[0] in "左右" else ""
    rest = m.string[m.end():m.end() + 1]
    return f"{by}走到{thing}后面" + ("," if rest not in ("", ",") else "")


def _robot_default(key: str):
    """The robot's own gait (``preferred_gait``) or speed (``speed_mm_s``), from planning's robot data."""
    from planning.tasks.robot import robot_data
    value = robot_data()[key]
    return int(value["default"]) if key == "speed_mm_s" else str(value)


# 一直走直到看到门, 走到看见门为止: up to the thing (a place named 看到门); the walk ends at it, a
# little past where it first came into sight
UNTIL_SEEN = re.compile(r"(?:一直)?((?:往|向|朝)(?:前|左|右|后))?(?:走|前进|行走)(?:,)?(?:直到|到|一直到)(?:能)?"
                        r"(?:看到|看见|发现)([^,]{1,8}?)(?:为止|就停下?|再停下?|停下|时停下?)?(?=$|,)")
# 往前走直到碰到墙, 前进直到遇到障碍物: as far as the way is free (走到墙边; a thing named 碰到墙 was
# walked to)
UNTIL_WALL = re.compile(r"(?:,)?(?:直到|一直到)(?:碰到|遇到|撞到|接近|靠近|走到|到达|到)?(?:前面的|前方的)?"
                        r"(?:墙边|墙壁|墙根|墙|障碍物|障碍)(?:为止|就停下?|再停下?|停下|时停下?)?(?=$|,|然后|再)")
# 沿着墙走, 贴着左边的墙往前走, 靠墙走: along the wall, forward, beside it (往前走到左边的墙旁边: the
# planner keeps the robot beside the wall and walks on as far as the way is free; it walked up to
# the wall ahead, or to a thing named 靠墙)
ALONG_WALL = re.compile(r"(?:沿着|沿|贴着|贴|顺着|顺|靠着|靠)(?:(左|右)(?:边|侧|手边)?(?:的)?)?(?:墙边|墙壁|墙根|墙面|墙)"
                        r"(?:往前|向前|朝前|一直)?(?:走|前进|行走|移动|行进)(?!到|过|进|去|向|往)")
# 那是什么, 有几个危险品, 包裹是什么颜色: a look (no action); 那 is the pointing's (这是什么 stays
# small talk, as the corpus has it)
WHAT_THERE = re.compile(r"^(?:那|那个|那边|那里|那儿)(?:的)?(?:是|有)(?:什么|啥)(?:东西)?(?:呀|啊|呢)?,?$")
HOW_MANY = re.compile(r"^(?:数一下|数数|数一数|统计一下)?(?:这里|那里|前面|周围)?(?:一共|总共)?有(?:几个|多少个|几|多少)"
                      r"(?:个)?([^,]{1,8}?)(?:呀|啊|呢)?,?$|^(?:数一下|数数|数一数)(?:有)?(?:几个|多少个)([^,]{1,8}?),?$")
WHAT_COLOUR = re.compile(r"^([^,]{1,8}?)(?:是什么颜色(?:的)?|是(?:红|蓝|绿|黄|黑|白|灰)色的吗|是不是(?:红|蓝|绿|黄|黑|白|灰)色的),?$")
_COUNTED_NOT_THINGS = ("米", "度", "秒", "分钟", "步", "电", "时间", "距离", "速度")
# 不是左转是右转, 不是a306而是a307, 不要左转，要右转: what is said after the correction alone (it
# turned left, then right)
NOT_BUT = re.compile(r"(?:^|(?<=,))(?:不是|不要)([^,是要]{1,15}?),?(?:而是|是|而|要)(?=[^,])")
# 等我回来, 等到我过来: a wait (回来 was the robot's, a step back)
WAIT_MY_RETURN = re.compile(r"等(?:到|着)?我(?:回来|过来|来|到了|回去)")
# 右臂往回收一点: drawn back (a limb moved, which way?); 左臂伸到最远: stretched out straight (to a thing
# named 最远)
DRAW_BACK = re.compile(r"(?:往回|向回)(?:收|缩)(?:回)?(?:来|去)?")
FULL_REACH = re.compile(r"伸(?:到|至)(?:最远|最长|最大|底|头|尽头)|完全伸(?:出|开)(?:来)?|伸到不能再伸")
# 剪一刀, 剪两刀: how many snips, not a thing named 刀 (剪刀 is the scissors)
SNIPS = re.compile(r"(?<=剪)(?:[一两二三四五几]|一下)刀")
# 去着火的地方, 去有危险品的地方: where the fire (the thing) is (a spot named 火的地方)
FIRE_SPOT = re.compile(r"(?:着火|起火|失火|有火|冒火|燃烧|冒烟)(?:的)?(?:地方|位置|地点)")
THING_SPOT = re.compile(r"(?<![没])有([^,的]{1,6}?)的(?:地方|位置|地点)")
# 往我指的方向走, 去我指的地方, 剪断我指的那根电线: the pointing's (no action: 我指的 was no word)
POINTED_AT = re.compile(r"(按照|按着|按|顺着|照着)?(?:我|你看我)(?:用手|手)?(?:所)?(?:指|指着|指向|手指)(?:的)(那边|这边|那里|这里|那儿|这儿"
                        r"|那个|这个|那根|这根|那条|这条|那块|这块|那只|这只|那件|这件)?")


# 把速度设置成50, 设置速度为六十: the speed set to a value, said as the lexicon's 速度设为
SPEED_SET = re.compile(r"速度(?:设置|设定|设)(?:成|为)|(?:设置|设定|设|调整|调|改)速度(?:为|成|到|至)")


_T2S = None


def _simplified(text: str) -> str:
    """Traditional → simplified characters (ASR engines often write 樓/裡/劃)."""
    global _T2S
    if _T2S is None:
        from opencc import OpenCC
        _T2S = OpenCC("t2s")
    return _T2S.convert(text)


# 1.前进两米 2.左转, 一、前进 二、左转, (1) 前进: an operator's numbered list (a place named 2);
# 第一步前进两米，第二步左转 and 第一点: the order said (it walked one step and turned to a 第)
LIST_MARK = re.compile(r"(?:^|(?<=[\s,]))(?:[(（]\s*(?:\d{1,2}|[一二三四五六七八九十])\s*[)）]"
                       r"|(?:\d{1,2}|[一二三四五六七八九十])[.)）:：](?!\d)|[一二三四五六七八九十],)\s*")
ORDINAL_STEP = re.compile(r"(?:^|(?<=,))\s*第[一二三四五六七八九十\d]{1,2}(?:步|点|项)(?:是|就是|要|先|再)?[:：]?\s*"
                          r"(?=[\u4e00-\u9fff])")


def normalise(text: str) -> str:
    """NFKC (full-width → ASCII), simplified characters, lower case, no control characters,
    ASR punctuation as commas."""
    t = unicodedata.normalize("NFKC", text)
    if HAN.search(t):
        t = _simplified(t)
    t = "".join(c for c in t if unicodedata.category(c)[0] != "C" or c in "\t\n")
    # 向前走...五米: an ASR ellipsis is a pause inside the clause, not a clause break.
    t = re.sub(r"\.{2,}|…+|。{2,}", " ", t)
    # 3~5米, 三米到五米: one range (its tilde is no clause break), read as numbers.MEASURE reads it
    t = collapse_ranges(t)
    t = t.lower().translate(_PUNCT_MAP)
    t = ORDINAL_STEP.sub("", LIST_MARK.sub(",", t))
    t = REPORT_WHEN_DONE.sub(lambda m: "完" + m.group(1) if m.group(1) else "", t)
    t = UNTIL_WALL.sub("到墙边", t)
    t = ALONG_WALL.sub(lambda m: f"往前走到{m.group(1) + '边的' if m.group(1) else ''}墙旁边", t)
    t = UNTIL_SEEN.sub(lambda m: (m.group(1) or "") + "走到" + m.group(2), t)
    t = BEFORE_CLAUSE.sub("之前", AFTER_CLAUSE.sub("以后", t))
    # 挪一挪, 转一转, 看一看: a reduplicated verb is the verb done a little.
    t = re.sub(r"([\u4e00-\u9fff])一\1", r"\1", t)
    # a三零六, 五零二房间: ASR spells room digits out; a room code has them as digits.
    t = ROOM_LETTER_DIGITS.sub(lambda m: m.group(1) + _digits(m.group(2)), t)
    t = ROOM_LETTER_O.sub(lambda m: m.group(1) + m.group(2).replace("o", "0")
                          if sum(c.isdigit() for c in m.group(2)) >= 2 else m.group(0), t)
    t = ROOM_DIGITS_WORD.sub(lambda m: _digits(m.group(1)) + m.group(2), t)
    t = ROOM_RANGE.sub(_room_range, t)
    t = ROOM_AFTER_VERB.sub(_room_after_verb, t)
    t = WALK_NUMBER.sub(r"\1\2米", TURN_NUMBER.sub(r"\1\2度", DEGREE_ANGLE.sub("度", t)))
    t = TABLE_ON.sub("桌子", EVERYWHERE.sub("四处", t))
    t = SPEED_VERB_FIRST.sub(r"把速度\1", FRONT_HEAD.sub(r"\1\2", t))
    t = START_SPOT.sub("起点", AROUND_TO.sub("", PAST_OBSTACLE.sub("", t)))
    t = WHICH_WAY.sub("", t)
    t = _repeated(PATROL_CORRIDOR.sub(_patrol, t))
    t = CORRIDOR_MIDDLE.sub(r"\1\2半程", OTHER_END.sub(r"\1远头", t))
    t = BEHIND_THING.sub(r"走到\1\2", GO_PAST.sub(_go_past, t))
    t = SIDE_OF_THING.sub(lambda m: f"{m.group(1)}{m.group(2)}旁边的{m.group(3)[0]}边", t)
    t = CLOSELY.sub("", RETREAT_FAST.sub("快速撤退", WALK_AND_LOOK.sub("向前走,观察", t)))
    t = TURN_BOTH_WAYS.sub("左转一点,然后右转一点", LOOK_BOTH_WAYS.sub("环顾四周", NEXT_STEP.sub("接下来", t)))
    t = WALK_BACK.sub(r"\1", WAY_THEN_AGAIN.sub(r"\2\1", HAND_SIDE.sub(r"\1\2边", t)))
    t = TURN_ROUND.sub("一圈", SET_DOWN_HERE.sub(r"\1放下", LET_GO.sub("松开夹钳", t)))
    t = MOVE_THING.sub("移开", MOVE_SELF.sub("", t))
    t = AFTER_EXIT.sub(",然后", TASK_DONE.sub("", LOOK_DONE.sub(lambda m: m.group(1) + ",然后", t)))
    t = ARRIVE_WHEN.sub(lambda m: re.sub(r"^(?:经过|路过|走过)", "走到", m.group(1)) + ",然后", t)
    t = PACED_OVER.sub(lambda m: ("慢慢" if m.group(1) in ("慢慢", "缓慢") else "快速") + "去那边", t)
    t = LIMB_RESET.sub(lambda m: "放下" + {"左手": "左臂", "右手": "右臂", "双手": "双臂"}.get(m.group(1), m.group(1)), t)
    t = LOOK_AROUND.sub("环顾四周", t)
    t = PAST_DOORS.sub(lambda m: f"{m.group(1)}到第{'二' if m.group(2) == '两' else m.group(2)}个门口", t)
    t = NEXT_ROOM.sub("前面的近处房间", NEAREST_ROOM.sub("近处房间", ORDINAL_ROOM.sub(_ordinal_room, t)))
    t = NEAREST.sub("最近的", BRING_BACK.sub(r"\1拿起来然后回来", TO_HERE.sub(r"\1过来", t)))
    t = BEFORE_FIRST.sub(r"\2,然后\1", t)
    t = NEARER.sub(lambda m: "往后一点" if "远" in m.group(0) else "往前一点", t)
    t = THROWN.sub(r"\1扔掉", t)
    t = FIND_PEOPLE.sub("看看有没有人", t)
    t = NEIGHBOUR.sub(lambda m: "对面房间" if m.group(1) in ("对面", "对门") else "隔壁房间", t)
    t = TURN_BACK.sub("掉头", TURN_BACK_AGAIN.sub("转", FACING_BACK.sub("转回来", t)))
    t = BOTH_ARMS.sub("两只手臂", LIMB_SIDE.sub(r"\1臂", WALKING_MODE.sub("放下两只手臂", t)))
    t = ABOUT.sub("", t)
    t = BACK_TO_REPORT.sub(r"\1", t)
    t = REPORT_SCENE.sub(lambda m: "观察" + (m.group(1) or "周围") + "情况", REPORT_SEEN.sub("观察", t))
    t = DELAY_FIRST.sub(r"等待\1,", t)
    t = MIDDLE_OF.sub(r"\1", t)
    t = GOODS_WORD.sub(lambda m: "危险品" if m.group(1) == "危险" else m.group(1) + "物", t)
    t = RESTORE_PLACE.sub("回到", t)
    t = PUT_BACK.sub("放回原处", CLOSE_TOOL.sub("合上", t))
    t = SAME_WAY_BACK.sub("回到刚才的位置", t)
    t = RETURN_TO_SPOT.sub(r"\1原来的位置", t)
    t = TO_THE_END.sub("到尽头", t)
    t = VIA.sub(_via, t)
    t = THROUGH.sub(r"沿\1走到尽头", t)
    t = ALONG_ON.sub(r"\1走到尽头", t)
    t = _guarded(LIMB_WITHDRAW.sub(r"\1收回来", WITHDRAW.sub("取消刚才的指令", t)))
    t = KEEP_GOING.sub(lambda m: ("往后" if "后退" in m.group(0) and not m.group(1) else m.group(1) or "往前")
                       + "走到墙边", t)
    t = HOME.sub("回到起点", t)
    t = PHOTO_SENT.sub("", PHOTO_WORD.sub("拍照", PICTURE_COUNT.sub("", t)))
    t = BODY_HEIGHT.sub(lambda m: "降低身体" if m.group(1) in ("降低", "放低", "减小", "减少") else "升高身体", t)
    t = TOOL_READY.sub(r"伸出\1", t)
    t = SPECULUM_SWITCH.sub(lambda m: ("收回" if m.group(1).startswith("关") else "伸出") + m.group(2), t)
    t = TURN_AT.sub(r"去\1,", OUT_OF.sub(r"离开\1,", t))
    t = OUT_THE_DOOR.sub(lambda m: "出去" if m.end() == len(t) else "出去,", t)
    t = FIND.sub("寻找", HEAD_LOOK.sub("", t))
    t = RESET.sub("收回窥镜,放下双臂,站起来", t)
    t = SPEED_SET.sub("速度设为", t)
    t = WHAT_THERE.sub("看看那边", NOT_BUT.sub("", t))
    t = WAIT_MY_RETURN.sub("等待", t)
    t = WHAT_COLOUR.sub(r"看看\1", HOW_MANY.sub(
        lambda m: m.group(0) if (m.group(1) or m.group(2)).endswith(_COUNTED_NOT_THINGS)
        else "看看有没有" + (m.group(1) or m.group(2)), t))
    t = FULL_REACH.sub("伸直", DRAW_BACK.sub("收回", SNIPS.sub("", t)))
    t = THING_SPOT.sub(r"\1", FIRE_SPOT.sub("火焰", t))
    t = POINTED_AT.sub(lambda m: ("往" if m.group(1) else "") + (m.group(2) or "那个"), t)
    t = GAIT_BACK.sub(lambda m: f"切换到{_robot_default('preferred_gait')}步态", t)
    if NORMAL_SPEED.search(t) or NORMAL_PACE.search(t):
        t = NORMAL_SPEED.sub(f"速度设为每秒{_robot_default('speed_mm_s')}毫米", t)
        t = NORMAL_PACE.sub(f"以每秒{_robot_default('speed_mm_s')}毫米的速度", t)
    t = HALF_PACE.sub("慢速", DOUBLE_SPEED.sub("加速", HALF_SPEED.sub("减速", t)))
    t = PER_SECOND_WALK.sub(r"以每秒\2\3的速度\1", t)
    t = ANOTHER_ROOM.sub(lambda m: ("去" if m.group(0).startswith("换") else "") + "近处房间", t)
    t = ALL_ROOMS.sub("各房间", OTHER_ROOMS.sub("其他各房间", t))
    t = FLOOR_BY_NUMBER.sub(lambda m: f"{_FLOOR_VIA[m.group(1)]}去{m.group(3)}楼", t)
    t = COUNTED_FLOORS.sub(r"\1楼\2层", t)
    t = SIDEWAYS.sub(lambda m: f"向{m.group(1) or m.group(2) or m.group(3)}横移"
                     if m.group(1) or m.group(2) or m.group(3) else "横移", t)
    t = CROUCH_WALK.sub(lambda m: "降低身体,然后" + ("前进" if m.group(1) in ("前进", "前行") else "向前走"), t)
    t = STAY_FOR.sub("等待", t)
    t = LOOK_ALL_ROUND.sub("环顾四周", LOOK_ROUND.sub("环顾四周", t))
    t = REPORT_ON_ARRIVAL.sub(r"去\1", t)
    t = WATCH.sub(lambda m: "看看" + m.group(1) if m.group(1) else "环顾四周", t)
    t = DASH.sub("快速前进", t)
    t = STAND_AT.sub(r"去\1", STAND_HERE.sub("停下", t))
    t = WHOLE_FLOOR.sub("检查各房间", t)
    t = LEAD_ME.sub("", t)
    t = CAN_SEE.sub(r"寻找\1", t)
    t = CAMERA_ON.sub("观察", ZOOM.sub(r"\1画面", t))
    t = CAREFUL.sub(r"\1", t)
    t = CARRY_OUT.sub(lambda m: f"拿起{m.group(1)}然后离开{m.group(2) or ''}然后放下", t)
    t = BA_MOVE_TO.sub(r"\1放到", CARRY_TO.sub(r"把\2\1到", t))
    t = AWAY_A_LITTLE.sub(r"离开\1一点", t)
    t = STOP_IN.sub(r"去\1", STOP_AT.sub(r"去\1", STOP_HERE.sub("停下", t)))
    t = WAIT_FOR_ME.sub("着", WAIT_AT.sub(r"去\1", WAIT_HERE.sub("", t)))
    t = WAIT_AWHILE.sub(lambda m: m.group(0) if _WAIT_LEAD.match(t[:m.start()])
                        and not (m.group(0)[0] != "停" and _WAIT_THEN.match(t, m.end())) else "等待", t)
    t = HOLD_STILL.sub("不动", HOLD_THIS.sub("", t))
    t = LOWER_IT.sub("放低", PART_MORE.sub(r"\1\2", t))
    t = BODY_SQUARE.sub(r"\1朝前转", t)
    t = BARE_SQUARE.sub(lambda m: "身体朝前转" if re.search("机身|身体|躯干", t[:m.start()]) else m.group(0), t)
    t = WHAT_IS.sub(lambda m: "看看" + m.group(1).removesuffix("的"), t)
    t = DIAGONAL_MOVE.sub(_diagonal_move, t)
    t = DIAGONAL_LOOK.sub(lambda m: _diagonal(m) + ",观察", DIAGONAL_TURN.sub(_diagonal, t))
    t = DIAGONAL_NOUN.sub(r"\1边", t)
    t = HAS_ANY.sub(lambda m: m.group(0) if m.group(1) in ("你", "您", "机器人", "你们", "我") else
                    f"{m.group(1)}有没有{m.group(2)}", t)      # 你有电吗 asks the robot, not a place
    t = DIAGONAL_HAS.sub(lambda m: _diagonal(m) + ",看看", t)
    t = re.sub(r"\s+", " ", t).strip()
    t = re.sub(r",+", ",", t).strip(",")
    return t


class Preprocessor:
    """normalise → remove stop words → jieba words with POS (offsets into the cleaned text)."""

    name = "preprocess"

    def __init__(self, lexicon: Lexicon):
        self.lexicon = lexicon
        self._lock = threading.RLock()
        self._pos = None
        self._each_re: Optional[re.Pattern] = None

    def _tokenizer(self):
        if self._pos is None:
            with self._lock:
                if self._pos is None:
                    import jieba
                    import jieba.posseg
                    jieba.setLogLevel(logging.WARNING)
                    tk = jieba.Tokenizer()
                    tk.initialize()
                    for w in self.lexicon.words():
                        if len(w) > 1 and HAN.search(w):
                            tk.add_word(w, freq=20000, tag=self.lexicon.pos_hint(w))
                    pos = jieba.posseg.POSTokenizer(tk)
                    list(pos.cut("向前走"))     # loads the user tags before first real use
                    self._pos = pos
        return self._pos

    def _each(self) -> tuple[re.Pattern, re.Pattern]:
        if self._each_re is None:
            words = "|".join(map(re.escape, sorted((w for w in self.lexicon.objects if not w.startswith(EACH)),
                                                   key=len, reverse=True)))
            self._each_re = (re.compile(EACH_THING + "(?=(?:" + words + "))"),
                             re.compile("(?<=把)(" + words + "|房间|屋子)" + ALL_OF))
        return self._each_re

    def __call__(self, utt: Utterance) -> Utterance:
        each, all_of = self._each()
        utt.norm = each.sub(EACH, all_of.sub(EACH + r"\1", HESITATION.sub("", normalise(utt.text))))
        rest = POLITE_TAIL.sub("", utt.norm)
        if HAN.search(rest):
            utt.norm = rest
        kept: list[str] = []
        breaks: set[int] = set()
        pos, length = 0, 0
        han = bool(HAN.search(utt.norm))
        for m in self.lexicon.match(utt.norm):
            if m.cls == "stop" or (han and m.cls == "wj" and utt.norm[m.start] == " "):
                piece = utt.norm[pos:m.start]
                kept.append(piece)
                length += len(piece)
                if m.cls == "stop":
                    utt.stop_removed.append(utt.norm[m.start:m.end])
                # No word spans a removed stop word or an ASR pause between two Chinese
                # characters (走 进到 is not 走进); 5 米 and a306 房间 stay joined.
                if m.cls == "stop" or (HAN.match(utt.norm[m.start - 1:m.start] or "x") and
                                       HAN.match(utt.norm[m.end:m.end + 1] or "x")):
                    breaks.add(length)
                pos = m.end
        kept.append(utt.norm[pos:])
        utt.clean = "".join(kept).replace(" ", "") if han else utt.norm
        utt.clean = re.sub(",+", ",", utt.clean).strip(",") if han else utt.clean
        utt.breaks = frozenset(b for b in breaks if 0 < b < len(utt.clean))
        utt.tokens = self.segment(utt.clean, utt.breaks)
        return utt

    def segment(self, text: str, breaks: frozenset = frozenset()) -> list[tuple[str, str, int, int]]:
        """jieba words with POS tags and character offsets; no word crosses a break."""
        out: list[tuple[str, str, int, int]] = []
        cuts = [0] + sorted(b for b in breaks if 0 < b < len(text)) + [len(text)]
        tok = self._tokenizer()
        for a, b in zip(cuts, cuts[1:]):
            with self._lock:
                pairs = [(p.word, p.flag) for p in tok.cut(text[a:b])] if b > a else []
            i = a
            for w, f in pairs:
                out.append((w, f, i, i + len(w)))
                i += len(w)
        return out
