"""The operator console in a real browser (Debian's chromium through Playwright)."""
import re

import pytest

pytestmark = pytest.mark.e2e

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream"]


@pytest.fixture
def page(robot):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        page = browser.new_page()
        yield page
        browser.close()


def login(page, host):
    page.goto(host.url + "/")
    assert "/login/" in page.url
    page.fill("#id_username", "operator")
    page.fill("#id_password", host.password)
    page.click("#login-submit")
    page.wait_for_selector("#command-text")


def test_wrong_password_stays_on_login(page, robot):
    page.goto(robot.url + "/login/")
    page.fill("#id_username", "operator")
    page.fill("#id_password", "wrong")
    page.click("#login-submit")
    assert page.locator(".error").count() == 1
    assert "/login/" in page.url


def test_login_type_command_and_see_the_robot_move(page, robot):
    host = robot
    login(page, host)
    page.wait_for_function("document.getElementById('link').dataset.state === 'on'", timeout=30000)
    page.wait_for_function("document.getElementById('pose').dataset.x !== undefined", timeout=30000)
    x0 = float(page.get_attribute("#pose", "data-x"))
    y0 = float(page.get_attribute("#pose", "data-y"))
    # the flat world has no floor of the building: no walls, no things of it on the map
    assert (page.get_attribute("#map", "data-floor"), page.get_attribute("#map", "data-things")) == ("", "")
    page.fill("#command-text", "向前走1米")
    page.press("#command-text", "Enter")
    # The Command shows as JSON and in bracket notation, the plan lists the walk.
    page.wait_for_function("document.getElementById('brackets').textContent.includes('Move')", timeout=30000)
    assert '"verb": "Move"' in page.text_content("#command-json")
    page.wait_for_selector("#plan li", timeout=30000)
    # each step as the operator reads it, its raw parameters in the tooltip
    assert page.get_attribute("#plan li", "data-type") == "walk"
    # (the speed and gait are the robot's own, which earlier tests may have changed)
    assert re.match(r"行走 1 m 向前 · \d+ mm/s · [123]\+[345]", page.text_content("#plan li .step"))
    assert page.get_attribute("#plan li .step", "title").startswith("walk ")
    page.wait_for_function("document.getElementById('command-status').dataset.status === 'done'", timeout=120000)
    page.wait_for_function(
        f"Math.hypot(document.getElementById('pose').dataset.x - {x0}, document.getElementById('pose').dataset.y - {y0}) > 0.8",
        timeout=30000)
    assert re.search(r"x -?\d+\.\d{3} m", page.text_content("#pose"))
    # the record lists it; a click puts its text back in the box
    page.fill("#command-text", "")
    assert "[组合模式·文字] 向前走1米" in page.text_content("#history li[data-status='done']")
    page.click("#history li[data-status='done']")
    assert page.input_value("#command-text") == "向前走1米"


def test_mode_buttons_switch_the_mode(page, robot):
    login(page, robot)
    page.click("button[data-mode='posture']")
    page.wait_for_selector("button[data-mode='posture'].active", timeout=10000)
    page.click("button[data-mode='combined']")
    page.wait_for_selector("button[data-mode='combined'].active", timeout=10000)


def test_asking_the_way_draws_the_route_and_sends_nothing(page, robot):
    """去a306怎么走 typed for a robot with no agent (it plans from the world's start): the console
    shows the route's length and time and the answered status; nothing is queued for the robot."""
    from hostproc import manage

    host = robot
    manage(host.env, "add_robot", "route-1")
    login(page, host)
    # picked at once, maybe before the host's first state (which names the default robot): it stays picked
    page.select_option("#robot", "route-1")
    page.fill("#command-text", "去a306怎么走")
    page.press("#command-text", "Enter")
    page.wait_for_function("document.getElementById('command-status').dataset.status === 'answered'", timeout=30000)
    assert "路线" in page.text_content("#messages") and "未发送" in page.text_content("#messages")
    assert page.get_attribute("#plan li", "data-type") == "follow_path"
    assert re.match(r"沿路线行走 \d+ 个路点 → \(45\.5, 3\.5\) 3楼", page.text_content("#plan li .step"))
    assert page.input_value("#robot") == "route-1"
    _, recs = host.request("GET", "/api/commands?limit=5")
    (rec,) = [r for r in recs["results"] if r["robot"] == "route-1"]
    assert rec["status"] == "answered" and rec["actions"] == []


def test_an_order_on_a_condition_says_what_waits_on_the_look(page, robot):
    """如果发现爆炸物就后退一米 typed in the console: the look is shown as sent and the messages say
    what waits on it; with no 爆炸物 in the flat world, the walk back shows as refused, with why, and
    the look in the history as having found none."""
    login(page, robot)
    page.wait_for_function("document.getElementById('link').dataset.state === 'on'", timeout=30000)
    page.fill("#command-text", "如果发现爆炸物就后退一米")
    page.press("#command-text", "Enter")
    page.wait_for_function("document.getElementById('messages').textContent.includes('先寻找爆炸物')", timeout=30000)
    page.wait_for_selector("#plan li[data-type='observe']", timeout=30000)
    page.wait_for_function(
        "document.getElementById('command-status').textContent.includes('没有发现爆炸物')", timeout=60000)
    assert page.get_attribute("#command-status", "data-status") == "rejected"
    assert "后退一米" in page.text_content("#command-status")
    # the history says what the look found and which record refused the walk back
    refused = page.get_attribute("#history li:first-child", "data-id")
    page.wait_for_function(
        f"[...document.querySelectorAll('#history li')].some((li) => li.textContent.includes('未发现爆炸物 → #{refused}'))",
        timeout=30000)


def test_a_command_waiting_for_a_pointing_is_the_one_shown(page, robot):
    """剪断那边的电线 in combined mode asks for a pointing: the panel shows that Cut, waiting (it showed
    the last command sent, as if that were what waits); 取消 drops it and the next command shows."""
    login(page, robot)
    page.click("button[data-mode='combined']")
    page.wait_for_selector("button[data-mode='combined'].active", timeout=10000)
    page.fill("#command-text", "剪断那边的电线")
    page.press("#command-text", "Enter")
    page.wait_for_selector("#prompt:not([hidden])", timeout=30000)
    assert page.get_attribute("#command-status", "data-status") == "waiting"
    assert page.text_content("#command-status") == "等待指向"
    assert page.text_content("#brackets").startswith("[['Cut'") and '"verb": "Cut"' in page.text_content("#command-json")
    assert page.locator("#plan li").count() == 0
    page.click("#cancel")
    page.wait_for_selector("#prompt", state="hidden", timeout=30000)
    page.fill("#command-text", "左转10度")
    page.press("#command-text", "Enter")
    page.wait_for_function("document.getElementById('brackets').textContent.startsWith(\"[['Turn'\")", timeout=30000)
    page.wait_for_function("document.getElementById('command-status').dataset.status === 'done'", timeout=120000)
