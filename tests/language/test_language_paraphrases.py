"""Wordings the corpus generator does not produce: synonyms, spoken numbers, ASR noise, word order."""
import pytest

from interaction.language import parse


def brief(text):
    out = []
    for a in parse(text).actions:
        d = {k: v for k, v in a.to_json().items() if v is not None}
        for k in ("object", "target"):
            if k in d:
                d[k] = d[k]["name"]
        out.append(d)
    return out


CASES = [
    ("那个你先往前走个五米然后呢再往左转", [{"verb": "Move", "direction": "forward", "distance": {"m": 5}},
                                 {"verb": "Turn", "direction": "left"}]),
    ("嗯向右转九十度吧", [{"verb": "Turn", "direction": "right", "angle_deg": 90}]),
    ("往前走 然后停下", [{"verb": "Move", "direction": "forward"}, {"verb": "Stop"}]),
    ("抬起左前腿", [{"verb": "PutUp", "use": "leg_1"}]),
    ("放下右后腿", [{"verb": "PutDown", "use": "leg_4"}]),
    ("抬起前左腿", [{"verb": "PutUp", "use": "leg_1"}]),          # front or side first: the same leg
    ("放下后右腿", [{"verb": "PutDown", "use": "leg_4"}]),
    ("抬起中左腿", [{"verb": "PutUp", "use": "leg_6"}]),
    # 右腿 with no place on the side is the limb that lifts (it was a thing named 右腿 to pick up)
    ("抬起右腿", [{"verb": "PutUp", "use": "right_limb"}]),
    ("放下左腿", [{"verb": "PutDown", "use": "left_limb"}]),
    ("抬起两条前腿", [{"verb": "PutUp", "use": "left_limb"}, {"verb": "PutUp", "use": "right_limb"}]),
    ("前进2米后左转", [{"verb": "Move", "direction": "forward", "distance": {"m": 2}},
                 {"verb": "Turn", "direction": "left"}]),
    ("身体往下降低十厘米", [{"verb": "PutDown", "use": "body", "direction": "down", "distance": {"m": 0.1}}]),
    ("把危险品从a306房间里拿出来", [{"verb": "TakeOut", "object": "危险品", "target": "a306"}]),
    ("用剪刀把电线剪断", [{"verb": "Cut", "use": "scissors", "object": "电线"}]),
    ("去那边把电线剪断", [{"verb": "Move"}, {"verb": "Cut", "object": "电线"}]),
    ("用夹钳夹起钥匙放进箱子", [{"verb": "Clamp", "use": "clamp", "object": "钥匙"},
                       {"verb": "Take", "use": "clamp", "object": "钥匙", "target": "箱子"}]),
    ("速度放慢一点", [{"verb": "ReduceSpeed"}]),
    ("把速度调到每秒100毫米", [{"verb": "Change", "speed": {"mm_s": 100}}]),
    ("步态切换为三加三", [{"verb": "Change", "gait": "3+3"}]),
    ("切换到四足模式", [{"verb": "Change", "gait": "2+4"}]),
    ("换成五足模式向前走两米", [{"verb": "Change", "gait": "1+5"},
                        {"verb": "Move", "direction": "forward", "distance": {"m": 2}}]),
    ("以150mm/s的速度后退", [{"verb": "MoveBack", "direction": "backward", "speed": {"mm_s": 150}}]),
    ("转90°", [{"verb": "Turn", "angle_deg": 90}]),
    ("沿着走廊走到电梯", [{"verb": "Move", "target": "电梯"}]),
    ("蹲下", [{"verb": "PutDown", "use": "body"}]),
    ("机身向左倾斜十度", [{"verb": "Turn", "use": "body", "direction": "left", "angle_deg": 10}]),
    ("向前走，到了维视酒店以后右转", [{"verb": "Move", "direction": "forward"},
                          {"verb": "Move", "target": "维视酒店"}, {"verb": "Turn", "direction": "right"}]),
    ("举起第二条腿保持十秒钟然后放下", [{"verb": "PutUp", "use": "leg_2"},
                           {"verb": "Keep", "use": "leg_2", "duration_s": 10},
                           {"verb": "PutDown", "use": "leg_2"}]),
    ("把灭火毯放进防爆罐", [{"verb": "Take", "object": "灭火毯", "target": "防爆罐"}]),
    ("检查新主楼三楼的走廊", [{"verb": "Observe", "target": "走廊"}]),
    ("向前走 5 米", [{"verb": "Move", "direction": "forward", "distance": {"m": 5}}]),
    ("把新主樓a306房間裡的危險品放進防爆罐", [{"verb": "Take", "object": "危险品", "target": "防爆罐"}]),
    ("請幫我向左轉90度", [{"verb": "Turn", "direction": "left", "angle_deg": 90}]),
    ("那里有没有危险品", [{"verb": "Observe", "object": "危险品"}]),
    ("剪断那根红色的电线", [{"verb": "Cut", "object": "电线"}]),
    ("去新主楼门前", [{"verb": "Move", "target": "门前"}]),          # one noun (门前 is not 门 + forward),
    ("走到图书馆入口", [{"verb": "Move", "target": "入口"}]),         # the place in `in`: planning goes to its door
    ("到维视酒店大门口", [{"verb": "Move", "target": "大门口"}]),
    ("坐电梯去五楼", [{"verb": "Move", "target": "五楼"}]),            # the elevator is the way, the floor the goal
    ("乘电梯到一楼大厅", [{"verb": "Move", "target": "一楼大厅"}]),      # an alias of 大厅
    ("返回出发的地方", [{"verb": "MoveBack", "direction": "backward", "target": "出发的地方"}]),   # a place (起点)
    ("降到一楼", [{"verb": "Move", "target": "一楼"}]),              # down to a place, not a speed
    ("减速到五十", [{"verb": "ReduceSpeedTo", "speed": {"mm_s": 50}}]),
    ("把两只手都抬起来", [{"verb": "PutUp", "use": "left_limb"}, {"verb": "PutUp", "use": "right_limb"}]),
    ("双手放下", [{"verb": "PutDown", "use": "left_limb"}, {"verb": "PutDown", "use": "right_limb"}]),
    ("用两只手抓住箱子", [{"verb": "PickUp", "object": "箱子"}]),   # grasped by the limb with the clamp
    ("后退到门口", [{"verb": "MoveBack", "direction": "backward", "target": "门口"}]),   # one action (rule 6)
    ("后退然后去a301", [{"verb": "MoveBack", "direction": "backward"}, {"verb": "Move", "target": "a301"}]),
    # a list of places after the first: the same verb for the rest (planning visits a302和a303 in turn)
    ("检查a301、a302和a303", [{"verb": "Observe", "target": "a301"}, {"verb": "Observe", "target": "a302和a303"}]),
    ("去a301、a302", [{"verb": "Move", "target": "a301"}, {"verb": "Move", "target": "a302"}]),
    ("拿起钥匙，a302", [{"verb": "PickUp", "object": "钥匙"}]),    # not after a place: nothing more
    ("搜查a301", [{"verb": "Observe", "target": "a301"}]),
    ("搜一下a302房间", [{"verb": "Observe", "target": "a302"}]),
    ("把窥视镜伸进门缝", [{"verb": "Stretch", "use": "speculum", "target": "门缝"}]),
    # 回到原地: back to where it was (a place, 起点); 原地转, 原地待命: on the spot, no place
    ("回到原地", [{"verb": "Move", "target": "原来的位置"}]),
    ("退回原处", [{"verb": "MoveBack", "direction": "backward", "target": "原来的位置"}]),
    ("原地向左转", [{"verb": "Turn", "direction": "left"}]),
    ("把钥匙放回原处", [{"verb": "Take", "object": "钥匙", "target": "原处"}]),    # the key's own spot, not the robot's start
    ("面向东边", [{"verb": "Turn", "direction": "east"}]),
    ("面朝北方然后前进三米", [{"verb": "Turn", "direction": "north"},
                    {"verb": "Move", "direction": "forward", "distance": {"m": 3}}]),
    ("朝向门口走", [{"verb": "Move", "target": "门口"}]),
    # a superlative of a part is how high or low, of the speed how fast
    ("把速度降到最低", [{"verb": "ReduceSpeedTo", "speed": {"level": "slow"}}]),
    ("速度调到最大", [{"verb": "IncreaseSpeedTo", "speed": {"level": "fast"}}]),
    ("把身体降到最低", [{"verb": "PutDown", "use": "body"}]),
    ("把左臂抬到最高", [{"verb": "PutUp", "use": "left_limb"}]),
    ("把左臂抬到最高处", [{"verb": "PutUp", "use": "left_limb"}]),
    ("以最快速度抬起左臂", [{"verb": "PutUp", "use": "left_limb", "speed": {"level": "fast"}}]),
    ("沿着走廊走到头", [{"verb": "Move", "target": "尽头"}]),       # as 沿着走廊走到尽头: the end ahead
    # along the corridor, nowhere said: to its end ahead; a distance or a place after it stays
    ("沿着走廊一直走", [{"verb": "Move", "target": "尽头"}]),
    ("顺着过道往前走然后左转", [{"verb": "Move", "target": "尽头"}, {"verb": "Turn", "direction": "left"}]),
    ("沿着走廊走三米", [{"verb": "Move", "target": "走廊", "distance": {"m": 3}}]),
    ("沿着走廊走到电梯", [{"verb": "Move", "target": "电梯"}]),
    # home is where the robot started; a count of pictures is neither a distance nor a thing
    ("回家", [{"verb": "Move", "target": "起点"}]),
    ("去a306然后回基地", [{"verb": "Move", "target": "a306"}, {"verb": "Move", "target": "基地"}]),
    ("拍几张照片", [{"verb": "Observe"}]),
    ("录一段视频", [{"verb": "Observe"}]),
    ("拍一张前面的照片", [{"verb": "Observe", "direction": "forward"}]),
    # to find is to look for; a head lifted or lowered to look is just the look
    ("找到被困人员后停下", [{"verb": "Observe", "object": "被困人员"}, {"verb": "Stop"}]),
    ("抬头看看", [{"verb": "Observe"}]),
    ("低头看一下", [{"verb": "Observe"}]),
    ("拿起箱子然后举高", [{"verb": "PickUp", "object": "箱子"}, {"verb": "PutUp"}]),
    # 复位: the resting pose, part by part
    ("复位", [{"verb": "TakeBack", "use": "speculum"}, {"verb": "PutDown", "use": "left_limb"},
            {"verb": "PutDown", "use": "right_limb"}, {"verb": "PutUp", "use": "body"}]),
    ("抬起左臂然后恢复初始姿态", [{"verb": "PutUp", "use": "left_limb"}, {"verb": "TakeBack", "use": "speculum"},
                        {"verb": "PutDown", "use": "left_limb"}, {"verb": "PutDown", "use": "right_limb"},
                        {"verb": "PutUp", "use": "body"}]),
    ("恢复原位", [{"verb": "Move", "target": "原来的位置"}]),
    ("远离火焰", [{"verb": "Leave", "target": "火焰"}]),                # away from a thing
    ("离桌子远一点", [{"verb": "Leave", "target": "桌子", "distance": {"amount": "little"}}]),
    # 去 / 过去 with nowhere said, before an action on a thing: to the thing (it asked for a direction)
    ("去拿包裹", [{"verb": "Move", "target": "包裹"}, {"verb": "PickUp", "object": "包裹"}]),
    ("用左手去拿包裹", [{"verb": "Move", "target": "包裹"}, {"verb": "PickUp", "use": "left_limb", "object": "包裹"}]),
    ("过去剪断电线", [{"verb": "Move", "target": "电线"}, {"verb": "Cut", "object": "电线"}]),
    ("左臂往下放一点", [{"verb": "PutDown", "use": "left_limb", "distance": {"amount": "little"}}]),
    # 放低一点 / 抬高一点 were verb words that kept no 一点: the arm lowered all the way
    ("把左臂放低一点", [{"verb": "PutDown", "use": "left_limb", "distance": {"amount": "little"}}]),
    ("机身抬高一点", [{"verb": "PutUp", "use": "body", "distance": {"amount": "little"}}]),
    ("右臂往回收一点", [{"verb": "TakeBack", "use": "right_limb", "distance": {"amount": "little"}}]),   # a Move asking which way
    ("左臂伸到最远", [{"verb": "Stretch", "use": "left_limb"}]),                   # to a thing named 最远
    ("剪断左边那根红色的电线", [{"verb": "Cut", "object": "电线"}]),      # its side said: nothing to point
    ("等我一下", [{"verb": "Keep"}]),
    ("保持这个姿势十秒", [{"verb": "Keep", "duration_s": 10}]),
    ("保持这样", [{"verb": "Keep"}]),
    ("送包裹到图书馆", [{"verb": "Take", "object": "包裹", "target": "图书馆"}]),    # as 把包裹送到图书馆
    ("环顾四周", [{"verb": "Observe"}]),
    # a limb moved a way with no verb said: its nudge (再 after the part is "more", not a new clause)
    ("右臂往左一点", [{"verb": "Move", "use": "right_limb", "direction": "left", "distance": {"amount": "little"}}]),
    ("左臂再往上一点", [{"verb": "Move", "use": "left_limb", "direction": "up", "distance": {"amount": "little"}}]),
    ("身体回正", [{"verb": "Turn", "use": "body", "direction": "forward"}]),     # square on the legs again
    ("身体左转十五度然后回正", [{"verb": "Turn", "use": "body", "direction": "left", "angle_deg": 15},
                      {"verb": "Turn", "use": "body", "direction": "forward"}]),
    ("那边是什么", [{"verb": "Observe"}]),                   # asks the pointing, as 看看那边
    ("前面是什么东西", [{"verb": "Observe", "direction": "forward"}]),
    ("往前走到底然后右转", [{"verb": "Move", "direction": "forward", "target": "尽头"}, {"verb": "Turn", "direction": "right"}]),
    ("保持当前速度前进", [{"verb": "Move", "direction": "forward"}]),
    ("把包裹放到地上", [{"verb": "PutDown", "object": "包裹"}]),      # 地上 is the floor: put down (no target)
    # what is there: a question about a place or a direction asks to look (it was talk)
    ("前面有什么", [{"verb": "Observe", "direction": "forward"}]),
    ("a301里有什么东西", [{"verb": "Observe", "object": "东西", "target": "a301"}]),
    ("有什么问题", []),
    # 带: to bring (it was a walk to the thing); 带回来 comes back with it to where it set out (it stayed
    # by the 包裹, then stepped a metre back)
    ("把包裹带回来", [{"verb": "PickUp", "object": "包裹"},
                {"verb": "MoveBack", "direction": "backward", "target": "刚才的位置"}]),
    ("把包裹带到a301", [{"verb": "Take", "object": "包裹", "target": "a301"}]),
    ("带上包裹去a301", [{"verb": "PickUp", "object": "包裹"}, {"verb": "Move", "target": "a301"}]),
    ("把钥匙带进a301", [{"verb": "Take", "object": "钥匙", "target": "a301"}]),
    # X有Y吗 asks what X有没有Y asks: look there for it
    ("前面有人吗", [{"verb": "Observe", "direction": "forward", "object": "人"}]),
    ("a306里有危险品吗？", [{"verb": "Observe", "object": "危险品", "target": "a306"}]),
    ("你有电吗", []),
    # after 把, moving a thing somewhere is putting it there (a Take); a part of the robot moves
    ("把危险品丢到防爆罐里", [{"verb": "Take", "object": "危险品", "target": "防爆罐"}]),
    ("把左边的包裹移到a301", [{"verb": "Take", "object": "包裹", "target": "a301"}]),
    ("把包裹挪到左边", [{"verb": "Take", "object": "包裹", "direction": "left"}]),
    ("把机身移到左边", [{"verb": "Move", "use": "body", "direction": "left"}]),
    # 小心一点: careful, not a little way
    ("小心一点慢慢往前走", [{"verb": "Move", "direction": "forward", "speed": {"level": "slow"}}]),
    ("仔细一点检查a301", [{"verb": "Observe", "target": "a301"}]),
    # every room: one place word the planner expands (所有 alone is a stop word)
    ("检查所有房间", [{"verb": "Observe", "target": "各房间"}]),
    ("依次检查每个房间有没有危险品", [{"verb": "Observe", "object": "危险品", "target": "各房间"}]),
    ("检查每一间屋子", [{"verb": "Observe", "target": "各房间"}]),
]


@pytest.mark.parametrize("text,want", CASES, ids=[c[0] for c in CASES])
def test_paraphrase(text, want):
    assert brief(text) == want


@pytest.mark.parametrize("text, word, place", [("去新主楼门前", "门前", "新主楼"), ("走到图书馆入口", "入口", "图书馆"),
                                               ("到维视酒店大门口", "大门口", "维视酒店"), ("去a306房间门口", "门口", "a306")])
def test_the_way_into_a_place_keeps_the_place(text, word, place):
    (a,) = parse(text).actions
    assert (a.verb, a.target.name, a.target.in_, a.direction) == ("Move", word, [place], None)
