#!/usr/bin/env python3
"""Independent decoder forward in NumPy (float64), for checking nova's libtorch decoder: the Qwen2,
Llama (llama3 RoPE scaling) and Phi-3 (fused qkv_proj / gate_up_proj, LongRoPE) families.

usage: numpy_reference.py MODEL_DIR CASE_JSON [TOLERANCE]
CASE_JSON: {"ids": [[int]], "logits": [[[float]]]} — token ids [B, T] and the logits [B, T, V] the
C++ decoder produced. Reads MODEL_DIR/config.json and MODEL_DIR/model.safetensors (F32, BF16 or F16)
with a header parser written here (no safetensors package), runs the forward, prints the largest
absolute logit difference and exits 0 when it is <= TOLERANCE (default 1e-4), 1 otherwise, 77 when
numpy is missing.
"""
import json
import struct
import sys

try:
    import numpy as np
except ImportError:
    sys.exit(77)


def read_safetensors(path):
    with open(path, "rb") as f:
        raw = f.read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8:8 + n])
    data = raw[8 + n:]
    out = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        b, e = info["data_offsets"]
        buf = data[b:e]
        dt = info["dtype"]
        if dt == "F32":
            a = np.frombuffer(buf, dtype="<f4").astype(np.float64)
        elif dt == "F16":
            a = np.frombuffer(buf, dtype="<f2").astype(np.float64)
        elif dt == "BF16":
            a = (np.frombuffer(buf, dtype="<u2").astype(np.uint32) << 16).view(np.float32).astype(np.float64)
        else:
            raise ValueError(f"{path}: {name}: unexpected dtype {dt}")
        out[name] = a.reshape(info["shape"])
    return out


def rms_norm(x, w, eps):
    return w * (x / np.sqrt(np.mean(x * x, axis=-1, keepdims=True) + eps))


def silu(x):
    return x / (1.0 + np.exp(-x))


def split_fused(cfg, W):
    """Phi-3 stores qkv_proj [(H + 2 kvH) hd, d] (rows q, k, v) and gate_up_proj [2 I, d] (rows
    gate, up); split them into the per-projection weights the forward below reads."""
    H = cfg["num_attention_heads"]
    kvH = cfg.get("num_key_value_heads", H)
    hd = cfg.get("head_dim", cfg["hidden_size"] // H)
    inter = cfg["intermediate_size"]
    for l in range(cfg["num_hidden_layers"]):
        p = f"model.layers.{l}."
        qkv = W.pop(p + "self_attn.qkv_proj.weight")
        assert qkv.shape[0] == (H + 2 * kvH) * hd
        W[p + "self_attn.q_proj.weight"] = qkv[: H * hd]
        W[p + "self_attn.k_proj.weight"] = qkv[H * hd: (H + kvH) * hd]
        W[p + "self_attn.v_proj.weight"] = qkv[(H + kvH) * hd:]
        gate_up = W.pop(p + "mlp.gate_up_proj.weight")
        assert gate_up.shape[0] == 2 * inter
        W[p + "mlp.gate_proj.weight"] = gate_up[:inter]
        W[p + "mlp.up_proj.weight"] = gate_up[inter:]


def forward(cfg, W, ids):
    d = cfg["hidden_size"]
    H = cfg["num_attention_heads"]
    kvH = cfg.get("num_key_value_heads", H)
    hd = cfg.get("head_dim", d // H)
    eps = cfg.get("rms_norm_eps", 1e-6)
    theta = cfg.get("rope_theta", 10000.0)
    T = len(ids)
    x = W["model.embed_tokens.weight"][ids]  # [T, d]
    # RoPE (rotate-half): angle[t, i] = t * theta^(-2i/hd)
    inv = theta ** (-np.arange(0, hd, 2) / hd)
    rs = cfg.get("rope_scaling")
    attention_factor = 1.0
    if rs and rs.get("rope_type", rs.get("type")) in ("longrope", "su"):
        # Phi-3 LongRoPE, from its definition: per-pair divisors, the short list while the
        # sequence fits the original context, cos/sin scaled by sqrt(1 + ln(s) / ln(L)).
        L = cfg.get("original_max_position_embeddings", 4096)
        ext = rs["long_factor"] if T > L else rs["short_factor"]
        assert len(ext) == hd // 2
        inv = inv / np.array(ext, dtype=np.float64)
        s = cfg.get("max_position_embeddings", 4096) / L
        attention_factor = rs.get("attention_factor") or (1.0 if s <= 1 else np.sqrt(1 + np.log(s) / np.log(L)))
    elif rs:  # Llama-3 "llama3" frequency scaling, from its definition
        assert rs.get("rope_type", rs.get("type")) == "llama3"
        L, lo, hi, fac = rs["original_max_position_embeddings"], rs["low_freq_factor"], rs["high_freq_factor"], rs["factor"]
        lam = 2 * np.pi / inv
        out = np.empty_like(inv)
        for i in range(len(inv)):
            if lam[i] < L / hi:
                out[i] = inv[i]  # high frequency: kept
            elif lam[i] > L / lo:
                out[i] = inv[i] / fac  # low frequency: slowed
            else:
                sm = (L / lam[i] - lo) / (hi - lo)
                out[i] = (1 - sm) * inv[i] / fac + sm * inv[i]
        inv = out
    ang = np.arange(T)[:, None] * inv[None, :]
    ang = np.concatenate([ang, ang], axis=-1)  # [T, hd]
    cos, sin = np.cos(ang) * attention_factor, np.sin(ang) * attention_factor

    def rope(v):  # v [heads, T, hd]
        h = hd // 2
        rot = np.concatenate([-v[..., h:], v[..., :h]], axis=-1)
        return v * cos + rot * sin

    causal = np.tril(np.ones((T, T), dtype=bool))
    for l in range(cfg["num_hidden_layers"]):
        p = f"model.layers.{l}."
        h = rms_norm(x, W[p + "input_layernorm.weight"], eps)

        def lin(name, v, bias=True):
            y = v @ W[p + name + ".weight"].T
            if bias and (p + name + ".bias") in W:
                y = y + W[p + name + ".bias"]
            return y

        q = lin("self_attn.q_proj", h).reshape(T, H, hd).transpose(1, 0, 2)
        k = lin("self_attn.k_proj", h).reshape(T, kvH, hd).transpose(1, 0, 2)
        v = lin("self_attn.v_proj", h).reshape(T, kvH, hd).transpose(1, 0, 2)
        q, k = rope(q), rope(k)
        rep = H // kvH
        k = np.repeat(k, rep, axis=0)  # head i uses kv head i // rep
        v = np.repeat(v, rep, axis=0)
        s = q @ k.transpose(0, 2, 1) / np.sqrt(hd)
        s = np.where(causal[None], s, -np.inf)
        s = np.exp(s - s.max(axis=-1, keepdims=True))
        s = s / s.sum(axis=-1, keepdims=True)
        a = (s @ v).transpose(1, 0, 2).reshape(T, H * hd)
        x = x + lin("self_attn.o_proj", a, bias=False)
        h = rms_norm(x, W[p + "post_attention_layernorm.weight"], eps)
        m = silu(lin("mlp.gate_proj", h, False)) * lin("mlp.up_proj", h, False)
        x = x + lin("mlp.down_proj", m, False)
    x = rms_norm(x, W["model.norm.weight"], eps)
    head = W["lm_head.weight"] if not cfg.get("tie_word_embeddings", False) else W["model.embed_tokens.weight"]
    return x @ head.T


def main():
    model_dir, case_path = sys.argv[1], sys.argv[2]
    with open(model_dir + "/config.json") as f:
        cfg = json.load(f)
    W = read_safetensors(model_dir + "/model.safetensors")
    if cfg.get("model_type") == "phi3":
        split_fused(cfg, W)
    tolerance = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-4
    with open(case_path) as f:
        case = json.load(f)
    worst = 0.0
    for ids, want in zip(case["ids"], case["logits"]):
        got = forward(cfg, W, np.array(ids))
        worst = max(worst, float(np.max(np.abs(got - np.array(want)))))
    print(f"max |logit difference| = {worst:.3g}")
    sys.exit(0 if worst <= tolerance else 1)


if __name__ == "__main__":
    main()
