"""HexCommand settings. Everything an operator may change comes from the environment.

Embedded defaults: SQLite under ``var/``, the in-memory channel layer, local-memory
cache. ``DATABASE_URL`` (e.g. ``postgres://…``) switches the database and
``REDIS_URL`` switches the channel layer and the cache to Redis: same code.
"""
import os
import warnings
from pathlib import Path

import dj_database_url

BASE_DIR = Path(__file__).resolve().parent.parent
VAR_DIR = Path(os.environ.get("HEX_VAR_DIR", BASE_DIR / "var"))
VAR_DIR.mkdir(parents=True, exist_ok=True)


def _env_bool(name, default):
    return os.environ.get(name, str(default)).lower() in ("1", "true", "yes", "on")


def _secret_key():
    key = os.environ.get("HEX_SECRET_KEY")
    if key:
        return key
    path = VAR_DIR / "secret_key"
    if not path.exists():
        import secrets

        path.write_text(secrets.token_urlsafe(50))
        path.chmod(0o600)
    return path.read_text().strip()


SECRET_KEY = _secret_key()
DEBUG = _env_bool("HEX_DEBUG", False)
ALLOWED_HOSTS = [h for h in os.environ.get("HEX_ALLOWED_HOSTS", "127.0.0.1,localhost,[::1]").split(",") if h]
CSRF_TRUSTED_ORIGINS = [o for o in os.environ.get("HEX_CSRF_TRUSTED_ORIGINS", "").split(",") if o]

INSTALLED_APPS = [
    "django.contrib.auth",
    "django.contrib.contenttypes",
    "django.contrib.sessions",
    "django.contrib.messages",
    "django.contrib.staticfiles",
    "channels",
    "hexweb.apps.HexwebConfig",
]

MIDDLEWARE = [
    "django.middleware.security.SecurityMiddleware",
    "whitenoise.middleware.WhiteNoiseMiddleware",
    "django.contrib.sessions.middleware.SessionMiddleware",
    "django.middleware.common.CommonMiddleware",
    "django.middleware.csrf.CsrfViewMiddleware",
    "django.contrib.auth.middleware.AuthenticationMiddleware",
    "django.contrib.messages.middleware.MessageMiddleware",
    "django.middleware.clickjacking.XFrameOptionsMiddleware",
]

ROOT_URLCONF = "hexweb.urls"
ASGI_APPLICATION = "hexweb.asgi.application"

TEMPLATES = [{
    "BACKEND": "django.template.backends.django.DjangoTemplates",
    "DIRS": [BASE_DIR / "templates"],
    "APP_DIRS": True,
    "OPTIONS": {"context_processors": [
        "django.template.context_processors.request",
        "django.contrib.auth.context_processors.auth",
        "django.contrib.messages.context_processors.messages",
    ]},
}]

DATABASES = {
    "default": dj_database_url.parse(
        os.environ.get("DATABASE_URL", f"sqlite:///{VAR_DIR / 'hexcommand.sqlite3'}"),
        conn_max_age=0,
    )
}
if DATABASES["default"]["ENGINE"].endswith("sqlite3"):
    # WAL + a busy timeout: the API, the robot link and the console write concurrently.
    DATABASES["default"]["OPTIONS"] = {
        "timeout": 20,
        "init_command": "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;",
        "transaction_mode": "IMMEDIATE",
    }

REDIS_URL = os.environ.get("REDIS_URL")
if REDIS_URL:
    CHANNEL_LAYERS = {"default": {"BACKEND": "channels_redis.core.RedisChannelLayer",
                                  "CONFIG": {"hosts": [REDIS_URL], "capacity": 1000}}}
    CACHES = {"default": {"BACKEND": "django.core.cache.backends.redis.RedisCache", "LOCATION": REDIS_URL}}
else:
    CHANNEL_LAYERS = {"default": {"BACKEND": "channels.layers.InMemoryChannelLayer",
                                  "CONFIG": {"capacity": 1000}}}
    CACHES = {"default": {"BACKEND": "django.core.cache.backends.locmem.LocMemCache"}}

DEFAULT_AUTO_FIELD = "django.db.models.BigAutoField"
AUTH_PASSWORD_VALIDATORS = []
LANGUAGE_CODE = "zh-hans"
TIME_ZONE = "UTC"
USE_I18N = True
USE_TZ = True

STATIC_URL = "static/"
STATICFILES_DIRS = [BASE_DIR / "static"]
STATIC_ROOT = VAR_DIR / "static"
# The host serves its own console files (no separate web server needed); finders avoid a collectstatic step.
WHITENOISE_USE_FINDERS = True
STATIC_ROOT.mkdir(parents=True, exist_ok=True)
# WhiteNoise streams files through a sync iterator; under ASGI Django warns on each file. Harmless here.
warnings.filterwarnings("ignore", message="StreamingHttpResponse must consume synchronous iterators")
WHITENOISE_AUTOREFRESH = DEBUG
LOGIN_URL = "/login/"
LOGIN_REDIRECT_URL = "/"
LOGOUT_REDIRECT_URL = "/login/"

# Request bodies: JSON API bodies are small; audio and frames have their own caps.
DATA_UPLOAD_MAX_MEMORY_SIZE = int(os.environ.get("HEX_MAX_BODY_BYTES", 25 * 1024 * 1024))
HEX_MAX_JSON_BYTES = int(os.environ.get("HEX_MAX_JSON_BYTES", 64 * 1024))
HEX_MAX_TEXT_CHARS = int(os.environ.get("HEX_MAX_TEXT_CHARS", 500))
HEX_MAX_FRAME_BYTES = int(os.environ.get("HEX_MAX_FRAME_BYTES", 2 * 1024 * 1024))
HEX_MAX_AUDIO_BYTES = int(os.environ.get("HEX_MAX_AUDIO_BYTES", 20 * 1024 * 1024))

# Robot link.
HEX_HEARTBEAT_S = float(os.environ.get("HEX_HEARTBEAT_S", 0.25))
HEX_ROBOT_STALE_S = float(os.environ.get("HEX_ROBOT_STALE_S", 3.0))
# a command sent while its robot was offline is delivered when it connects, unless it is older
# than this: then it is cancelled with the reason (yesterday's orders are not carried out today)
HEX_RESEND_MAX_AGE_S = float(os.environ.get("HEX_RESEND_MAX_AGE_S", 3600.0))
# A route blocked by something the map does not show is planned again round it, at most this
# many times for one command (0: never; the operator says what next)
HEX_DETOURS = int(os.environ.get("HEX_DETOURS", 2))
# CPU work (parsing, planning, inference) runs on a bounded pool, never on the event loop.
HEX_WORKERS = int(os.environ.get("HEX_WORKERS", 2))
# Interaction: mode at start, fusion window, dialogue timeouts.
HEX_DEFAULT_MODE = os.environ.get("HEX_DEFAULT_MODE", "combined")
HEX_NEEDS_TIMEOUT_S = float(os.environ.get("HEX_NEEDS_TIMEOUT_S", 10.0))
HEX_CONFIRM_DESTRUCTIVE = _env_bool("HEX_CONFIRM_DESTRUCTIVE", True)
HEX_POSTURE_BACKEND = os.environ.get("HEX_POSTURE_BACKEND", "landmarks")
HEX_POSTURE_STABLE_FRAMES = int(os.environ.get("HEX_POSTURE_STABLE_FRAMES", 5))

LOGGING = {
    "version": 1,
    "disable_existing_loggers": False,
    "formatters": {"plain": {"format": "%(asctime)s %(levelname)s %(name)s: %(message)s"}},
    "handlers": {"console": {"class": "logging.StreamHandler", "formatter": "plain"}},
    "root": {"handlers": ["console"], "level": os.environ.get("HEX_LOG_LEVEL", "INFO")},
    "loggers": {"django.channels.server": {"level": "WARNING"}},
}
# Frames the console's capture flow records, in the layout `python -m interaction.postures train` reads.
HEX_POSTURE_DATASET_DIR = Path(os.environ.get("HEX_POSTURE_DATASET_DIR", VAR_DIR / "postures-dataset"))
# Stages loaded at service start (in the background) rather than on their first use.
HEX_WARM_UP = os.environ.get("HEX_WARM_UP", "language,planning,speech,postures")
