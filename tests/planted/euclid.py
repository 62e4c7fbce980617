PLANTED: list = []
