"""Headless Chromium for the 3-D viewer's pages: Debian's chromium and chromium-driver through
python3-selenium, WebGL by SwiftShader (no GPU needed). Used by tests/python/test_viewer.py and
scripts/reproduce.py."""

import shutil


def chromium(width=1280, height=800):
    """A headless Chromium WebDriver that keeps the page's console messages."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage",
                f"--window-size={width},{height}", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--disable-gpu-sandbox"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(shutil.which("chromedriver") or "/usr/bin/chromedriver")
    return webdriver.Chrome(service=service, options=options)


def open_viewer(driver, page, timeout=60):
    """Loads a viewer page (a pathlib.Path) and waits until it is ready."""
    from selenium.webdriver.support.ui import WebDriverWait
    driver.get(page.resolve().as_uri())
    WebDriverWait(driver, timeout).until(
        lambda d: d.execute_script("return !!(window.marlViewer && window.marlViewer.ready)"))


def console_errors(driver):
    """The page's console errors and uncaught exceptions since the last call."""
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def slide_to(driver, t):
    """Moves the time slider to t as a person would: its value, then its input event."""
    driver.execute_script(
        "const s = document.getElementById('slider'); s.value = String(arguments[0]);"
        "s.dispatchEvent(new Event('input'));", t)


def screenshot(page, png, t, width=1280, height=720):
    """A picture of the viewer page at time t; raises on console errors."""
    driver = chromium(width, height)
    try:
        open_viewer(driver, page)
        slide_to(driver, t)
        driver.save_screenshot(str(png))
        errors = console_errors(driver)
        if errors:
            raise RuntimeError(f"{page}: console errors {errors}")
    finally:
        driver.quit()
