"""
The errors of the locomotion layer that name an argument of a library function.

A library function names its own parameter (``joint_range``); only a command-line
layer knows how a user spells it (``--range``), and
:meth:`ArgumentError.spelled` lets it say so.
"""

NO_VALUE = object()


class ArgumentError(ValueError):
    """
    A bad or missing value of a named argument.

    :param name: the function's parameter, e.g. ``'joint_range'``
    :param value: the value given, or ``NO_VALUE`` when one is missing
    :param problem: what is wrong; ``{name}`` in it stands for the argument's spelling
    """

    def __init__(self, name, value, problem):
        """Keep the parts; the message is :meth:`spelled` with the parameter's name."""
        self.name, self.value, self.problem = name, value, problem
        super().__init__(self.spelled())

    def spelled(self, spelling=None):
        """
        Return the message with the argument spelled as the caller's user knows it.

        :param spelling: e.g. ``'--range'``; default: ``'<name> ='``, as in
            ``joint_range = 4.0: must be in (0, pi] rad``
        """
        if spelling is None:
            head, spelling = f'{self.name} =', self.name
        else:
            head = spelling
        problem = self.problem.replace('{name}', spelling)
        if self.value is NO_VALUE:
            return problem
        value = self.value
        if isinstance(value, float):
            value = f'{value:g}'
        elif not isinstance(value, (int, list)):
            value = repr(value)
        return f'{head} {value}: {problem}'
