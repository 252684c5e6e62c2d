# PLACEHOLDER - to be replaced by the loader helper.
ACTION_SUBSETS = {}
MSR_ACTION_NAMES = {}


def load_msr_action3d(*args, **kwargs):
    raise NotImplementedError
