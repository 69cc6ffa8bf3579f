"""interaction.speech: Chinese speech in, Transcript (and Command) out, with no network.

Public face::

    decode_audio(data, fmt=None) -> np.ndarray          # float32, 16 kHz mono; SpeechError on bad input
    transcribe(audio, t_start=0.0) -> Transcript        # bytes or samples; corrected + raw text, t0/t1
    understand(audio) -> (Transcript, Command)          # through interaction.language.parse
    UtteranceSegmenter(16000).feed(chunk, t) / .flush() # streaming VAD → [(audio, t0, t1)]
    SpeechStream(fmt).feed(bytes) / .close()            # WebSocket frames (webm/opus or PCM) → utterances
    prepare_model() -> Path                             # joins the bundled Whisper base, checked
    warm_up()                                           # load model, VAD, lexicon at service start

Settings from the environment: HEX_ASR_ENGINE (faster-whisper), HEX_ASR_MODEL_PATH,
HEX_ASR_CONSTRAINED (the grammar-constrained second pass, on by default), HEX_ASR_ADAPTER
(the second pass's decoder adapter: the shipped one with the bundled model, ``0`` none, or a file).
"""
import torch as _torch

# torch's thread pool must start before CTranslate2 is loaded: started after it, the
# constrained pass's decoder (plain torch) ran ten times slower, both OpenMP runtimes
# spinning on the same cores. Setting the count (to its own default) starts the pool.
_torch.set_num_threads(_torch.get_num_threads())
from .audio import decode_audio, encode_wav
from .correction import correct
from .errors import SpeechError
from .model import prepare_model
from .recognizer import Transcript, transcribe, understand, warm_up
from .settings import SpeechSettings
from .stream import SpeechStream
from .vad import UtteranceSegmenter

__all__ = ["SpeechError", "SpeechSettings", "SpeechStream", "Transcript", "UtteranceSegmenter",
           "correct", "decode_audio", "encode_wav", "prepare_model", "transcribe", "understand",
           "warm_up"]
