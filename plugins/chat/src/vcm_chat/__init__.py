"""vcm-chat: the chat world. People join a room of their real city with a head of their
own, type, and every face in the room speaks the message and shows what it feels.

``vcm chat serve RECIPE`` builds the recipe's world, then serves the web client and the
WebSocket protocol of ``docs/chat-protocol.md``.
"""

__version__ = "0.1.0"
