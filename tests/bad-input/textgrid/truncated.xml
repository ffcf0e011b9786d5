<PHONEME time="0.5" textgrid="truncated.TextGrid"/>
