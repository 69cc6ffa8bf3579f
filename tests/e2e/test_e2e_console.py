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
    page.fill("#command-text", "向前走1米")
    page.press("#command-text", "Enter")
    # The Command shows as JSON and in bracket notation, the plan lists the walk.
    page.wait_for_function("document.getElementById('brackets').textContent.includes('Move')", timeout=30000)
    assert '"verb": "Move"' in page.text_content("#command-json")
    page.wait_for_selector("#plan li", timeout=30000)
    assert page.text_content("#plan li").startswith("walk")
    page.wait_for_function("document.getElementById('command-status').dataset.status === 'done'", timeout=120000)
    page.wait_for_function(
        f"Math.hypot(document.getElementById('pose').dataset.x - {x0}, document.getElementById('pose').dataset.y - {y0}) > 0.8",
        timeout=30000)
    assert re.search(r"x -?\d+\.\d{3} m", page.text_content("#pose"))


def test_mode_buttons_switch_the_mode(page, robot):
    login(page, robot)
    page.click("button[data-mode='posture']")
    page.wait_for_selector("button[data-mode='posture'].active", timeout=10000)
    page.click("button[data-mode='combined']")
    page.wait_for_selector("button[data-mode='combined'].active", timeout=10000)
