<PHONEME time="0.5" textgrid="count-too-small.TextGrid"/>
