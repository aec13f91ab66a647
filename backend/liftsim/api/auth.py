"""API keys (LIFTSIM_API_KEYS="name:key,name:key"): who owns a request.

Only SHA-256 digests of the keys are kept; a presented key is hashed and compared with every
stored digest by hmac.compare_digest (constant time, no early exit). With no keys configured
the API is in open local mode and every request belongs to owner "local".
"""

from __future__ import annotations

import hashlib
import hmac
import time

from liftsim.settings import Settings

LOCAL_OWNER = "local"


def _digest(key: str) -> bytes:
    return hashlib.sha256(key.encode()).digest()


class KeyStore:
    def __init__(self, settings: Settings):
        self._entries = [(name, _digest(key)) for name, key in settings.api_key_pairs()]
        secret = settings.secret_key.encode() or hashlib.sha256(
            b"liftsim-scene-url\0" + b"".join(sorted(d for _, d in self._entries))
        ).digest()
        self._secret = secret

    @property
    def open_mode(self) -> bool:
        return not self._entries

    def owner_for(self, key: str | None) -> str | None:
        """The owner's name for a valid key (LOCAL_OWNER in open mode), else None."""
        if self.open_mode:
            return LOCAL_OWNER
        if not key:
            return None
        presented = _digest(key)
        found = None
        for name, digest in self._entries:
            if hmac.compare_digest(presented, digest):
                found = name
        return found

    # Signed, expiring URLs for resources a browser loads without headers (the viser client
    # fetches scene.viser itself). Same secret on every API process sharing the key list. A token
    # names exactly the jobs it opens: one job (its scene), or a job and its ghost (the compare
    # scene); the MAC covers the whole list, so a one-job token never opens a pair.
    @staticmethod
    def _resource(job_id: str, ghost: str | None) -> str:
        return job_id if ghost is None else f"{job_id}\0ghost\0{ghost}"

    def _mac(self, owner: str, resource: str, expires: int) -> str:
        return hmac.new(self._secret, f"{owner}\0{resource}\0{expires}".encode(), hashlib.sha256).hexdigest()[:32]

    def sign(self, owner: str, job_id: str, ttl_s: int = 3600, ghost: str | None = None) -> str:
        expires = int(time.time()) + ttl_s
        return f"{expires}.{self._mac(owner, self._resource(job_id, ghost), expires)}"

    def verify(self, token: str, job_id: str, ghost: str | None = None) -> str | None:
        """The owner a scene token was issued to, if it is valid for exactly `job_id` (and `ghost`,
        when given) and unexpired."""
        try:
            expires_s, mac = token.split(".", 1)
            expires = int(expires_s)
        except ValueError:
            return None
        if expires < time.time():
            return None
        owners = [LOCAL_OWNER] if self.open_mode else [name for name, _ in self._entries]
        resource = self._resource(job_id, ghost)
        found = None
        for owner in owners:
            if hmac.compare_digest(self._mac(owner, resource, expires), mac):
                found = owner
        return found
