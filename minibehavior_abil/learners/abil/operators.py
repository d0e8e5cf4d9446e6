"""One behaviour policy per knowledge-base operator, trained on the abduced segments.

Each policy is restricted to its operator's primitive actions and sees the operator's argument objects through
the ``roles`` observation. The head is behaviour cloning (``abil-bc``) or a Decision Transformer (``abil-dt``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch

from minibehavior_abil.learners.bc import BCConfig, BCNet, BCPolicy, train_bc
from minibehavior_abil.learners.dt import (
    DecisionTransformer,
    DTConfig,
    DTContext,
    DTState,
    build_windows,
    train_dt,
)
from minibehavior_abil.learners.modules import obs_to_tensors

NUM_ROLES = 2


def _bc_config(config: Any) -> BCConfig:
    return BCConfig(d_model=config.d_model, layers=config.layers, n_head=config.n_head, lr=config.lr,
                    batch_size=config.batch_size, steps=config.steps, seed=config.seed, device=config.device)  # fmt: skip


def _dt_config(config: Any) -> DTConfig:
    return DTConfig(d_model=config.d_model, n_head=config.n_head, context=config.context, lr=config.lr,
                    batch_size=config.batch_size, steps=config.steps, seed=config.seed, device=config.device,
                    encoder_layers=config.layers)  # fmt: skip


class OperatorPolicies:
    """Operator name -> trained head, with the per-episode state of the DT contexts."""

    def __init__(
        self, head: str, nets: dict[str, torch.nn.Module], masks: dict[str, np.ndarray], device
    ) -> None:
        self.head, self.nets, self.masks, self.device = head, nets, masks, device
        self.runners = {
            name: (BCPolicy(net, torch.as_tensor(masks[name], device=device)) if head == "bc"
                   else DTContext(net, action_mask=torch.as_tensor(masks[name], device=device)))
            for name, net in nets.items()
        }  # fmt: skip

    def new_state(self, operator: str) -> Any:
        """Fresh per-episode state of one operator's head (a DT context; nothing for BC)."""
        return DTState() if self.head == "dt" else None

    def act_many(self, operator: str, states: Sequence[Any], observations: Sequence[dict],
                 legal: Sequence[np.ndarray | None]) -> list[int]:  # fmt: skip
        """The operator head's actions for several episodes in one forward pass (within each ``legal``)."""
        runner = self.runners.get(operator)
        if runner is None:  # an operator never seen in the demonstrations: turn
            return [0] * len(observations)
        masks = [None if m is None else torch.as_tensor(m, device=self.device) for m in legal]
        if self.head == "bc":
            return runner.act_many(range(len(observations)), observations, None, masks)
        return runner.step(states, observations, masks)

    def state_dicts(self) -> dict[str, Any]:
        """Weights of every head, keyed ``op/<name>``."""
        return {f"op/{name}": net.state_dict() for name, net in self.nets.items()}

    def spec(self) -> dict[str, Any]:
        """What :meth:`from_state` needs besides the weights."""
        return {"head": self.head, "masks": {name: mask.tolist() for name, mask in self.masks.items()}}

    @classmethod
    def from_state(cls, spec: dict[str, Any], state: dict[str, Any], config: Any, device) -> OperatorPolicies:
        """Rebuild from :meth:`spec` and :meth:`state_dicts`."""
        nets = {}
        for name in spec["masks"]:
            net = _new_net(spec["head"], config).to(device)
            net.load_state_dict(state[f"op/{name}"])
            nets[name] = net.eval()
        masks = {name: np.asarray(mask, dtype=bool) for name, mask in spec["masks"].items()}
        return cls(spec["head"], nets, masks, device)


def _new_net(head: str, config: Any) -> torch.nn.Module:
    if head == "bc":
        return BCNet(_bc_config(config), num_roles=NUM_ROLES)
    return DecisionTransformer(_dt_config(config), num_roles=NUM_ROLES)


def train_operator_policies(
    segments: Sequence, operator_actions: dict[str, np.ndarray], config: Any, device: torch.device
) -> OperatorPolicies:
    """Train one head per operator that occurs in the segments."""
    by_operator: dict[str, list] = {}
    for segment in segments:
        by_operator.setdefault(segment.operator, []).append(segment)
    nets, masks = {}, {}
    for name, parts in sorted(by_operator.items()):
        mask = operator_actions[name].copy()
        for part in parts:  # a demonstration may use an action the schema lists elsewhere: keep it learnable
            mask[np.asarray(part.actions)] = True
        torch_mask = torch.as_tensor(mask, device=device)
        net = _new_net(config.head, config).to(device)
        if config.head == "bc":
            obs = obs_to_tensors([p.observations for p in parts], device)
            actions = torch.as_tensor(
                np.concatenate([p.actions for p in parts]), dtype=torch.long, device=device
            )
            train_bc(net, obs, actions, torch_mask)
        else:
            train_dt(net, build_windows(parts, config.context, device), torch_mask)
        nets[name], masks[name] = net.eval(), mask
    return OperatorPolicies(config.head, nets, masks, device)
