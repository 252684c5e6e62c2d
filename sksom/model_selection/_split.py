# PLACEHOLDER - to be replaced by the loader helper.
class CrossSubjectSplit:
    pass


class ThesisSplit:
    pass
